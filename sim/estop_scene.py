"""The e-stop scene: an arm holds a switch and pushes it into a snap latch.

The arm is the built-in UR5e-class arm or any MJCF arm named by file (:class:`ArmFile`);
both go the same way (:mod:`sim.assembly`): the robot's spec gets the scene's parts
(:func:`parts_mjcf`) at the world origin and the tool (:func:`tool_mjcf`) at its flange.

Geometry (all lengths [m]; the box frame sits at the centre of the box's top surface, z
up, x along the row of five slots, y across; slot ``i`` is at x = (i - 3) * pitch):

- A floor (z = 0) and a static box whose top plate (4 mm) has five rectangular openings,
  1 mm larger than the switch in x and y, with 1 mm chamfers and a keyway on the +y side
  that lets the switch's ridge through. Under each opening a guide (walls on -y, +-x) and a
  seat 26 mm below the top surface.
- Under the +y edge of each opening a hinged hook (axis x) with a capsule tip: spring
  1 N m/rad, preloaded against its rest stop by ``springref``, stop ``solreflimit="0.002 1"``.
- The switch, a 20 x 14 x 40 mm block held by the tool at ``TOOL_LENGTH_NOMINAL_M + z_u``
  along the flange z axis; on its +y face a ridge (convex mesh prism) with a 45 deg lead-in
  on its lower, leading side and a flat retaining face on top. The ridge's apex passes the
  hook tip's centre 1.5 mm before the switch bottom reaches the seat, so the hook snaps
  back over the ridge's flat face and latches the switch.

Contact settings and options follow the project's MuJoCo notes (:mod:`sim.physics`): 1 ms,
``implicitfast``, elliptic cone, ``impratio`` 10, ``solref 0.005 1``, ``solimp 0.95 0.99
0.0005``, margin 0 on the scene's geoms; collision flags pinned (``multiccd``, ``nativeccd``).

Collision bits: bit 0 = arm and tool adapter, bit 1 = switch. The arm collides with the
floor and the box (safety); the switch with the box's plate, guides, seats and the hooks;
nothing else is tested, which keeps ``mj_step`` cheap.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import mujoco
import numpy as np
from numpy.typing import NDArray

from sim.arm import ARM_COLLISION_BITS, ArmFile, prepare_arm
from sim.assembly import (
    AssembledScene,
    CompiledScene,
    assemble_scene,
    compile_scene,
    episode_model,
    file_stamp,
    piece_mjcf,
)
from sim.assembly import (
    xyz_text as _fmt,  # short: it sits inside long MJCF f-strings
)
from sim.errors import SimError

FloatArray = NDArray[np.float64]

N_SLOTS = 5
CONTACT_STIFFNESS_N_M = 2.2e6
"""The stiffest contact of the scene [N/m]: the switch's corner pressed onto the box top,
measured from the raw force's step at the slow z search's first contact (docs/approach.md,
"The contact stiffness": up to 44 N at 15 mm/s on the built-in arm, 3.2 kg). The runtime's
impact-speed cap takes it for every contact of the tool (docs/impact.md)."""
SLOT_PITCH_M = 0.040
"""Distance between neighbouring slot centres along the box x axis [m]."""

SWITCH_SIZE_X_M = 0.020
SWITCH_SIZE_Y_M = 0.014
SWITCH_HEIGHT_M = 0.040
"""Tall enough to stand 14 mm proud of the box top when seated: with a grasp error z_u of
-5 mm the tool adapter (which ends at the switch's nominal top) still clears the box by
9 mm (at 30 mm it landed on the plate before the switch reached its seat)."""
SWITCH_MASS_KG = 0.05

TOOL_LENGTH_NOMINAL_M = 0.100
"""Flange origin to the switch bottom ("tip"), along the flange z axis, nominal [m]."""

SLOT_OPENING_X_M = 0.021
SLOT_OPENING_Y_M = 0.015
SLOT_CHAMFER_M = 0.001
PLATE_THICKNESS_M = 0.004
SEAT_DEPTH_M = 0.026
"""Seat (bottom stop) below the box's top surface [m]."""

RIDGE_PROTRUSION_M = 0.0016
RIDGE_WIDTH_M = 0.006
RIDGE_TOP_HEIGHT_M = 0.0045
"""Height of the ridge's flat retaining face above the switch bottom [m]."""

KEYWAY_HALF_WIDTH_M = 0.004
KEYWAY_DEPTH_M = 0.0019
"""How far the keyway reaches beyond the opening's +y edge [m]."""

HOOK_TIP_RADIUS_M = 0.0006
HOOK_TIP_Y_M = 0.0082
"""Hook tip (capsule axis) at rest, slot frame y [m]: 0.6 mm off the switch face."""
HOOK_TIP_Z_M = -0.020
HOOK_HINGE_Y_M = 0.0105
HOOK_HINGE_Z_M = -0.006
HOOK_STIFFNESS_NM_RAD = 1.0
HOOK_PRELOAD_RAD = 0.03
"""The spring's rest angle lies this far beyond the stop: 0.03 N m of preload."""
HOOK_RANGE_RAD = 0.35

SEAT_SOLREF_S = 0.015
"""Seat contact time constant [s]; mixed with the switch's 0.005 s it gives 0.01 s, the
soft end of the range the MuJoCo notes found plausible. The hook's spring energy throws
the switch (and the ~7 kg effective arm mass at the flange) onto the seat at ~50 mm/s;
with 0.005 s the impact peaked at 65-70 N, with 0.01 s at ~35-45 N."""

BOX_TOP_NOMINAL_M = (0.45, 0.0, 0.10)
"""Nominal world position of the box frame (top surface, middle slot) [m]."""
BOX_HALF_X_M = 0.12
BOX_HALF_Y_M = 0.03

TOOL_BODY = "tool_mount"
"""The tool's root body, at the flange pose in the F/T site's body: adapter and switch."""
SWITCH_BODY = "switch"
SWITCH_GEOMS = ("switch_block", "switch_ridge")
BOX_BODY = "box"


def hook_joint_name(slot: int) -> str:
    """Name of the hook hinge of ``slot`` (1..5)."""
    return f"hook_{slot}"


def hook_tip_geom_name(slot: int) -> str:
    """Name of the capsule tip geom of the hook of ``slot`` (1..5)."""
    return f"hook_tip_{slot}"


def slot_offset_m(slot: int) -> float:
    """x of the centre of ``slot`` (1..5) in the box frame [m]."""
    _check_slot(slot)
    return (slot - 3) * SLOT_PITCH_M


ESTOP_HOME_Q_BY_SLOT: dict[int, tuple[float, ...]] = {
    1: (2.773035, -1.717517, 2.386812, -2.240091, -1.570796, -1.939354),
    2: (2.810452, -1.608789, 2.292008, -2.254016, -1.570796, -1.901937),
    3: (2.840858, -1.510621, 2.192321, -2.252496, -1.570796, -1.871531),
    4: (2.866079, -1.419608, 2.087986, -2.239175, -1.570796, -1.846310),
    5: (2.887353, -1.333296, 1.978870, -2.216370, -1.570796, -1.825036),
}
"""Home joint angles [rad] per slot: flange z straight down, flange x along world x, switch
bottom 40 mm above the slot's nominal top surface. Solved offline by damped least squares
(``tests/sim/test_estop_scene.py`` checks the pose)."""

ESTOP_HOME_Q: tuple[float, ...] = ESTOP_HOME_Q_BY_SLOT[3]
"""Home joint angles [rad] for the default slot 3."""

HOME_HEIGHT_ABOVE_SLOT_M = 0.040


@dataclass(frozen=True)
class EstopSceneParams:
    """Per-episode truth of the e-stop scene."""

    slot: int = 3
    """The target slot, 1..5."""
    box_dx_m: float = 0.0
    """True box position minus nominal along the box frame's x [m]."""
    box_dy_m: float = 0.0
    """The same along y [m]."""
    box_yaw_rad: float = 0.0
    """True box yaw minus nominal, about the box frame's z axis [rad]."""
    z_u_m: float = 0.0
    """True grasp offset error along the flange z axis [m] (positive: switch further from
    the flange)."""
    friction: float = 0.3
    """Sliding friction coefficient of every contact."""
    hook_stiffness_nm_rad: float = HOOK_STIFFNESS_NM_RAD
    """The latch spring of every hook [N m/rad] (its preload angle stays, so the preload
    torque scales with it)."""


def _check_slot(slot: int) -> None:
    if not 1 <= slot <= N_SLOTS:
        raise SimError(f"unknown slot {slot}; slots are 1, 2, 3, 4, 5")



def _chamfered_block(
    x0: float, x1: float, y0: float, y1: float, chamfer: tuple[bool, bool, bool, bool]
) -> list[float]:
    """Vertices of a plate piece (top at z = 0), top edges chamfered at -x, +x, -y, +y."""
    t, c = PLATE_THICKNESS_M, SLOT_CHAMFER_M
    ix0 = x0 + (c if chamfer[0] else 0.0)
    ix1 = x1 - (c if chamfer[1] else 0.0)
    iy0 = y0 + (c if chamfer[2] else 0.0)
    iy1 = y1 - (c if chamfer[3] else 0.0)
    verts: list[float] = []
    for xa, xb, ya, yb, z in (
        (x0, x1, y0, y1, -t),
        (x0, x1, y0, y1, -c),
        (ix0, ix1, iy0, iy1, 0.0),
    ):
        verts += [xa, ya, z, xb, ya, z, xb, yb, z, xa, yb, z]
    return verts


def _plate_pieces() -> list[list[float]]:
    ax, ay = SLOT_OPENING_X_M / 2, SLOT_OPENING_Y_M / 2
    kx, ky = KEYWAY_HALF_WIDTH_M, ay + KEYWAY_DEPTH_M
    centres = [slot_offset_m(i) for i in range(1, N_SLOTS + 1)]
    edges = [-BOX_HALF_X_M] + [e for c in centres for e in (c - ax, c + ax)] + [BOX_HALF_X_M]
    pieces = []
    for j in range(N_SLOTS + 1):
        pieces.append(
            _chamfered_block(
                edges[2 * j],
                edges[2 * j + 1],
                -BOX_HALF_Y_M,
                BOX_HALF_Y_M,
                (j > 0, j < N_SLOTS, False, False),
            )
        )
    pieces.append(
        _chamfered_block(-BOX_HALF_X_M, BOX_HALF_X_M, -BOX_HALF_Y_M, -ay, (False,) * 3 + (True,))
    )
    for c in centres:
        pieces.append(
            _chamfered_block(c - ax, c - kx, ay, BOX_HALF_Y_M, (False, True, True, False))
        )
        pieces.append(
            _chamfered_block(c + kx, c + ax, ay, BOX_HALF_Y_M, (True, False, True, False))
        )
        pieces.append(
            _chamfered_block(c - kx, c + kx, ky, BOX_HALF_Y_M, (False, False, True, False))
        )
    return pieces


def _ridge_vertices() -> list[float]:
    """Triangular prism on the switch's +y face (switch frame: bottom centre, z up)."""
    y_in = SWITCH_SIZE_Y_M / 2 - 0.0005
    y_out = SWITCH_SIZE_Y_M / 2 + RIDGE_PROTRUSION_M
    z_top = RIDGE_TOP_HEIGHT_M
    z_low = z_top - (y_out - y_in)  # 45 deg lead-in from the apex down to inside the block
    verts: list[float] = []
    for x in (-RIDGE_WIDTH_M / 2, RIDGE_WIDTH_M / 2):
        verts += [x, y_in, z_low, x, y_out, z_top, x, y_in, z_top]
    return verts


def _box_xml() -> tuple[str, str]:
    """Mesh assets and the box body text."""
    assets = []
    geoms = []
    for k, verts in enumerate(_plate_pieces()):
        assets.append(f'<mesh name="plate_{k}" vertex="{_fmt(verts)}"/>')
        geoms.append(f'<geom name="plate_{k}" type="mesh" mesh="plate_{k}" class="plate"/>')
    wall_h = (BOX_TOP_NOMINAL_M[2] - PLATE_THICKNESS_M) / 2
    wall_z = -PLATE_THICKNESS_M - wall_h
    for name, pos, size in (
        ("wall_xn", (-BOX_HALF_X_M + 0.0015, 0.0, wall_z), (0.0015, BOX_HALF_Y_M, wall_h)),
        ("wall_xp", (BOX_HALF_X_M - 0.0015, 0.0, wall_z), (0.0015, BOX_HALF_Y_M, wall_h)),
        ("wall_yn", (0.0, -BOX_HALF_Y_M + 0.0015, wall_z), (BOX_HALF_X_M, 0.0015, wall_h)),
        ("wall_yp", (0.0, BOX_HALF_Y_M - 0.0015, wall_z), (BOX_HALF_X_M, 0.0015, wall_h)),
    ):
        geoms.append(
            f'<geom name="{name}" type="box" pos="{_fmt(pos)}" size="{_fmt(size)}" class="outer"/>'
        )
    guide_h = (SEAT_DEPTH_M - PLATE_THICKNESS_M) / 2
    guide_z = -PLATE_THICKNESS_M - guide_h
    gx = SLOT_OPENING_X_M / 2 + 0.001
    gy = SLOT_OPENING_Y_M / 2 + 0.001
    for i in range(1, N_SLOTS + 1):
        c = slot_offset_m(i)
        geoms.append(
            f'<geom name="seat_{i}" type="box" pos="{_fmt((c, 0.0, -SEAT_DEPTH_M - 0.001))}" '
            f'size="{_fmt((gx + 0.001, 0.013, 0.001))}" solref="{SEAT_SOLREF_S} 1" class="guide"/>'
        )
        geoms.append(
            f'<geom name="guide_yn_{i}" type="box" pos="{_fmt((c, -gy - 0.001, guide_z))}" '
            f'size="{_fmt((gx, 0.001, guide_h))}" class="guide"/>'
        )
        for side, sx in (("xn", -1.0), ("xp", 1.0)):
            geoms.append(
                f'<geom name="guide_{side}_{i}" type="box" '
                f'pos="{_fmt((c + sx * (gx + 0.001), 0.003, guide_z))}" '
                f'size="{_fmt((0.001, 0.012, guide_h))}" class="guide"/>'
            )
        geoms.append(_hook_xml(i, c))
    body = (
        f'<body name="{BOX_BODY}" pos="{_fmt(BOX_TOP_NOMINAL_M)}">\n'
        + "\n".join(geoms)
        + "\n</body>"
    )
    return "\n".join(assets), body


def _hook_xml(slot: int, x_m: float) -> str:
    arm_len = HOOK_HINGE_Z_M - HOOK_TIP_Z_M
    web_half_y = (HOOK_HINGE_Y_M - HOOK_TIP_Y_M) / 2
    return f"""<body name="hook_body_{slot}" pos="{_fmt((x_m, HOOK_HINGE_Y_M, HOOK_HINGE_Z_M))}">
<joint name="{hook_joint_name(slot)}" type="hinge" axis="1 0 0" range="0 {HOOK_RANGE_RAD}"
 stiffness="{HOOK_STIFFNESS_NM_RAD}" springref="{-HOOK_PRELOAD_RAD}" damping="0.002"
 armature="2e-5" solreflimit="0.002 1"/>
<inertial pos="0 -0.001 {-arm_len / 2:.9g}" mass="0.003" diaginertia="2e-7 2e-7 2e-8"/>
<geom name="hook_arm_{slot}" type="box" size="0.004 0.0006 {arm_len / 2:.9g}"
 pos="0 0 {-arm_len / 2:.9g}" class="visual"/>
<geom name="hook_web_{slot}" type="box" size="0.004 {web_half_y:.9g} 0.0005"
 pos="0 {(HOOK_TIP_Y_M - HOOK_HINGE_Y_M) / 2:.9g} {-arm_len:.9g}" class="visual"/>
<geom name="{hook_tip_geom_name(slot)}" type="capsule" size="{HOOK_TIP_RADIUS_M} 0.0045"
 pos="0 {HOOK_TIP_Y_M - HOOK_HINGE_Y_M:.9g} {-arm_len:.9g}" quat="0.70710678 0 0.70710678 0"
 class="hook"/>
</body>"""



def parts_mjcf() -> str:
    """The MJCF document of the scene's world: floor, light, the box with its hooks."""
    box_assets, box_body = _box_xml()
    classes = """<default class="plate"><geom contype="0" conaffinity="3" rgba="0.9 0.8 0.2 1"/>
</default>
<default class="outer"><geom contype="0" conaffinity="1" rgba="0.9 0.8 0.2 1"/></default>
<default class="guide"><geom contype="0" conaffinity="2" rgba="0.5 0.5 0.5 1"/></default>
<default class="hook"><geom contype="0" conaffinity="2" rgba="0.2 0.2 0.9 1"/></default>
<default class="visual"><geom contype="0" conaffinity="0" mass="0" rgba="0.2 0.2 0.9 1"/>
</default>"""
    world = f"""<light pos="0.4 0 1.5" dir="0 0 -1"/>
<geom name="floor" type="plane" size="1 1 0.01" contype="0" conaffinity="1"/>
{box_body}"""
    return piece_mjcf("estop_parts", classes, box_assets, world)


def tool_mjcf() -> str:
    """The MJCF document of the tool: one body ``TOOL_BODY``, its frame the flange's.

    The adapter collides like the arm (bit 0); the switch hangs ``TOOL_LENGTH_NOMINAL_M``
    below the flange, turned so its z axis points back up at it.
    """
    adapter_len = TOOL_LENGTH_NOMINAL_M - SWITCH_HEIGHT_M
    asset = f'<mesh name="switch_ridge" vertex="{_fmt(_ridge_vertices())}"/>'
    classes = f"""<default class="adapter"><geom contype="{ARM_COLLISION_BITS[0]}"
 conaffinity="{ARM_COLLISION_BITS[1]}" group="1" rgba="0.6 0.65 0.7 1"/></default>
<default class="switch"><geom contype="2" conaffinity="0" rgba="0.8 0.1 0.1 1"/></default>"""
    body = f"""<body name="{TOOL_BODY}" gravcomp="1">
<geom name="adapter" type="box" size="0.015 0.012 {adapter_len / 2:.9g}"
 pos="0 0 {adapter_len / 2:.9g}" mass="0.15" class="adapter"/>
<body name="{SWITCH_BODY}" pos="0 0 {TOOL_LENGTH_NOMINAL_M:.9g}" quat="0 1 0 0" gravcomp="1">
<site name="switch_tip" pos="0 0 0" size="0.002"/>
<geom name="switch_block" type="box" class="switch"
 size="{SWITCH_SIZE_X_M / 2:.9g} {SWITCH_SIZE_Y_M / 2:.9g} {SWITCH_HEIGHT_M / 2:.9g}"
 pos="0 0 {SWITCH_HEIGHT_M / 2:.9g}" mass="{SWITCH_MASS_KG}"/>
<geom name="switch_ridge" type="mesh" mesh="switch_ridge" class="switch" mass="0.001"/>
</body>
</body>"""
    return piece_mjcf("estop_tool", classes, asset, body)


def estop_spec(robot: ArmFile | None = None) -> AssembledScene:
    """The nominal scene (no per-episode deviations) around ``robot`` (None: built-in arm).

    Raises :class:`RobotModelError` if the robot file cannot carry the scene.
    """
    return assemble_scene(prepare_arm(robot), parts_mjcf(), tool_mjcf())


def estop_mjcf(robot: ArmFile | None = None) -> str:
    """The MJCF text of the nominal scene around ``robot`` (None: the built-in arm)."""
    scene = estop_spec(robot)
    compile_scene(scene, robot, "the e-stop scene")
    return str(scene.spec.to_xml())


@lru_cache(maxsize=8)
def _base_scene(robot: ArmFile | None, stamp: tuple[int, int] | None) -> CompiledScene:
    """``stamp`` (:func:`sim.assembly.file_stamp`) keys the cache, so an edit is picked up."""
    return compile_scene(estop_spec(robot), robot, "the e-stop scene")


def _yaw_quat(yaw_rad: float) -> FloatArray:
    return np.array([math.cos(yaw_rad / 2), 0.0, 0.0, math.sin(yaw_rad / 2)])


def build_estop_model(
    params: EstopSceneParams, robot: ArmFile | None = None
) -> mujoco.MjModel:
    """A fresh model of the scene with the episode's true box pose, grasp offset, friction.

    ``robot``: the arm, from an MJCF file; None for the built-in UR5e-class arm. The
    friction applies to the scene's own geoms (box, hooks, floor, tool); the robot's keep
    theirs. Raises :class:`RobotModelError` naming the robot element at fault.
    """
    _check_slot(params.slot)
    if params.friction <= 0.0:
        raise SimError(f"friction must be positive, got {params.friction}")
    if params.hook_stiffness_nm_rad <= 0.0:
        raise SimError(f"the latch stiffness must be positive, got {params.hook_stiffness_nm_rad}")
    box_pos = np.array(BOX_TOP_NOMINAL_M) + np.array([params.box_dx_m, params.box_dy_m, 0.0])
    model = episode_model(_base_scene(robot, file_stamp(robot)), BOX_BODY, box_pos,
                          _yaw_quat(params.box_yaw_rad), params.friction)
    switch = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, SWITCH_BODY)
    model.body_pos[switch] = [0.0, 0.0, TOOL_LENGTH_NOMINAL_M + params.z_u_m]
    for i in range(1, N_SLOTS + 1):
        hook = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, hook_joint_name(i))
        model.jnt_stiffness[hook] = params.hook_stiffness_nm_rad
    return model


def nominal_frames(slot: int) -> dict[str, tuple[FloatArray, FloatArray]]:
    """Nominal world poses (position [m], 3x3 rotation) of ``box``, ``slot``, ``slot_1..5``.

    Each slot frame sits at the centre of the opening on the top surface, z up, x along the
    row of slots, y across. ``slot`` is the chosen one.
    """
    _check_slot(slot)
    box_p = np.array(BOX_TOP_NOMINAL_M)
    frames: dict[str, tuple[FloatArray, FloatArray]] = {"box": (box_p, np.eye(3))}
    for i in range(1, N_SLOTS + 1):
        frames[f"slot_{i}"] = (box_p + np.array([slot_offset_m(i), 0.0, 0.0]), np.eye(3))
    p, r = frames[f"slot_{slot}"]
    frames["slot"] = (p.copy(), r.copy())
    return frames


def home_flange_target(slot: int) -> tuple[FloatArray, FloatArray]:
    """The flange pose that ``ESTOP_HOME_Q_BY_SLOT[slot]`` reaches (position [m], rotation)."""
    p, _ = nominal_frames(slot)["slot"]
    target = p + np.array([0.0, 0.0, TOOL_LENGTH_NOMINAL_M + HOME_HEIGHT_ABOVE_SLOT_M])
    return target, np.diag([1.0, -1.0, -1.0])
