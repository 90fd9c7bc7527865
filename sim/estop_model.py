"""The e-stop scene as a MuJoCo model: the parts and the tool written as MJCF, put around
the arm, and each episode's model with its true box pose, grasp offset and friction.

The arm is the built-in UR5e-class arm or any MJCF arm named by file (:class:`ArmFile`);
both go the same way (:mod:`sim.assembly`): the robot's spec gets the scene's parts
(:func:`parts_mjcf`) at the world origin and the tool (:func:`tool_mjcf`) at its flange.
The geometry, its dimensions and names are :mod:`sim.estop_scene`'s.

Contact settings and options follow the project's MuJoCo notes (:mod:`sim.physics`): 1 ms,
``implicitfast``, elliptic cone, ``impratio`` 10, ``solref 0.005 1``, ``solimp 0.95 0.99
0.0005``, margin 0 on the scene's geoms; collision flags pinned (``multiccd``, ``nativeccd``).

Collision bits: bit 0 = arm and tool adapter, bit 1 = switch. The arm collides with the
floor and the box (safety); the switch with the box's plate, guides, seats and the hooks;
nothing else is tested, which keeps ``mj_step`` cheap.
"""

from __future__ import annotations

import math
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
from sim.estop_scene import (
    BOX_BODY,
    BOX_HALF_X_M,
    BOX_HALF_Y_M,
    BOX_TOP_NOMINAL_M,
    HOOK_HINGE_Y_M,
    HOOK_HINGE_Z_M,
    HOOK_PRELOAD_RAD,
    HOOK_RANGE_RAD,
    HOOK_STIFFNESS_NM_RAD,
    HOOK_TIP_RADIUS_M,
    HOOK_TIP_Y_M,
    HOOK_TIP_Z_M,
    KEYWAY_DEPTH_M,
    KEYWAY_HALF_WIDTH_M,
    N_SLOTS,
    PLATE_THICKNESS_M,
    RIDGE_PROTRUSION_M,
    RIDGE_TOP_HEIGHT_M,
    RIDGE_WIDTH_M,
    SEAT_DEPTH_M,
    SEAT_SOLREF_S,
    SLOT_CHAMFER_M,
    SLOT_OPENING_X_M,
    SLOT_OPENING_Y_M,
    SWITCH_BODY,
    SWITCH_HEIGHT_M,
    SWITCH_MASS_KG,
    SWITCH_SIZE_X_M,
    SWITCH_SIZE_Y_M,
    TOOL_BODY,
    TOOL_LENGTH_NOMINAL_M,
    EstopSceneParams,
    check_slot,
    hook_joint_name,
    hook_tip_geom_name,
    slot_offset_m,
)

FloatArray = NDArray[np.float64]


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
    check_slot(params.slot)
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
