"""The 2D peg-in-hole scene: the arm holds a cylindrical peg over a slot in a fixed part.

The arm is the built-in UR5e-class arm or an MJCF arm (:class:`ArmFile`); the scene's
parts (:func:`parts_mjcf`) and tool (:func:`tool_mjcf`) are attached the same way as the
e-stop scene's (:mod:`sim.assembly`), with the pinned physics of :mod:`sim.physics`.

Why a round peg in a slot. The method poses peg-in-hole as a planar problem: the peg
moves in y, z and theta (the rotation about x) and every contact state is drawn in the
y-z plane. A cylinder in a slot whose walls are planes normal to y, long in x, is exactly
that: whatever x the peg has (within the slot), its contacts with the slot are the same,
and a tilted peg touches a wall with one point of its bottom rim, the 2D "corner". A round
hole would add contacts out of the y-z plane once x is off.

Geometry (lengths [m]). The hole frame sits at the centre of the slot's opening on the
part's top surface, z up, y across the slot, x along it. The slot is ``peg diameter +
clearance`` wide (y), ``SLOT_LENGTH_FACTOR`` peg diameters long (x) and ``depth`` deep;
its two long top edges carry a 45 deg chamfer of ``chamfer`` (0: sharp edges). The part
is built from boxes (left and right blocks, two end blocks, the floor; with a chamfer, two
boxes turned 45 deg); it is fixed (no joint), at ``PART_TOP_NOMINAL_M`` plus the
episode's offsets, turned by the episode's angle about the hole frame's x axis.

The peg hangs ``TOOL_LENGTH_M`` below the flange along the flange z axis, rigidly (like
the e-stop tool), its body frame at the centre of its bottom face, z pointing back up at
the flange.

Collision bits: bit 0 = arm and tool adapter, bit 1 = peg. The part collides with both;
the floor with the arm only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import mujoco
import numpy as np

from sim.arm import ARM_COLLISION_BITS, ArmFile, prepare_arm
from sim.assembly import (
    AssembledScene,
    CompiledScene,
    FloatArray,
    assemble_scene,
    compile_scene,
    episode_model,
    file_stamp,
    piece_mjcf,
)
from sim.assembly import xyz_text as _fmt  # short: it sits inside long MJCF f-strings
from sim.errors import SimError

PEG_LENGTH_M = 0.040
PEG_MASS_KG = 0.03
TOOL_LENGTH_M = 0.100
"""Flange origin to the centre of the peg's bottom face, along the flange z axis [m]."""

PART_TOP_NOMINAL_M = (0.45, 0.0, 0.10)
"""Nominal world position of the hole frame (the opening's centre on the top surface) [m]."""
PART_HALF_M = 0.030
"""Half the part's width in x and y [m]."""
PART_BASE_M = 0.010
"""Material under the hole's floor [m]."""
SLOT_LENGTH_FACTOR = 2.0
"""Slot length along x in peg diameters: 5 mm of room at each end for a 10 mm peg."""

HOME_HEIGHT_ABOVE_HOLE_M = 0.040
PEG_HOME_Q: tuple[float, ...] = (2.840858, -1.510621, 2.192321, -2.252496, -1.570796, -1.871531)
"""Home joint angles [rad]: flange z straight down, flange x along world x, peg bottom
``HOME_HEIGHT_ABOVE_HOLE_M`` above the nominal hole frame. Solved offline by damped least
squares; ``tests/sim/test_peg_scene.py`` checks the pose."""

TOOL_BODY = "peg_tool"
PEG_BODY = "peg"
PEG_GEOM = "peg"
PART_BODY = "part"
PART_GEOMS_BASE = ("part_left", "part_right", "part_end_xn", "part_end_xp", "part_floor")
CHAMFER_GEOMS = ("chamfer_left", "chamfer_right")


@dataclass(frozen=True)
class PegSceneParams:
    """The peg-in-hole scene's dimensions [m] and one episode's truth."""

    peg_diameter_m: float = 0.010
    """The peg's diameter [m]."""
    clearance_m: float = 0.0004
    """Slot width minus peg diameter [m]."""
    depth_m: float = 0.010
    """Top surface to the slot's floor [m]."""
    chamfer_m: float = 0.0005
    """Leg of the 45 deg chamfer on both long top edges [m]; 0 for sharp edges."""
    part_dy_m: float = 0.0
    """Truth: the part's position minus nominal along world y [m]."""
    part_dz_m: float = 0.0
    """Truth: the same along world z [m]."""
    part_theta_rad: float = 0.0
    """Truth: the part's rotation about the hole frame's x axis [rad]."""
    friction: float = 0.3
    """Sliding friction coefficient of the scene's contacts."""

    @property
    def slot_width_m(self) -> float:
        """Width of the slot across y [m]."""
        return self.peg_diameter_m + self.clearance_m

    @property
    def dimensions(self) -> tuple[float, float, float, float]:
        """The fields that shape the model (the cache key of its compiled form)."""
        return (self.peg_diameter_m, self.clearance_m, self.depth_m, self.chamfer_m)


def check_dimensions(p: PegSceneParams) -> None:
    """Raise :class:`SimError` for dimensions the scene cannot build or the arm not use."""
    if not 0.002 <= p.peg_diameter_m <= 0.030:
        raise SimError(f"peg diameter must be 2 to 30 mm, got {p.peg_diameter_m * 1e3:g} mm")
    if not 0.0 < p.clearance_m <= 0.005:
        raise SimError(
            f"clearance must be above 0 and at most 5 mm, got {p.clearance_m * 1e3:g} mm")
    if not 0.001 <= p.depth_m <= PEG_LENGTH_M - 0.010:
        raise SimError(f"hole depth must be 1 to {(PEG_LENGTH_M - 0.010) * 1e3:g} mm (the peg is "
                       f"{PEG_LENGTH_M * 1e3:g} mm long), got {p.depth_m * 1e3:g} mm")
    if not 0.0 <= p.chamfer_m <= min(0.003, p.depth_m / 2):
        raise SimError(f"chamfer must be 0 to {min(3.0, p.depth_m * 500):g} mm, got "
                       f"{p.chamfer_m * 1e3:g} mm")
    if p.friction <= 0.0:
        raise SimError(f"friction must be positive, got {p.friction}")



def _box(name: str, lo: tuple[float, float, float], hi: tuple[float, float, float],
         cls: str) -> str:
    """A box geom spanning ``lo``..``hi`` (corners, body frame)."""
    centre = [(a + b) / 2 for a, b in zip(lo, hi, strict=True)]
    half = [(b - a) / 2 for a, b in zip(lo, hi, strict=True)]
    return (f'<geom name="{name}" type="box" pos="{_fmt(centre)}" size="{_fmt(half)}" '
            f'class="{cls}"/>')


def _chamfer_xml(p: PegSceneParams, name: str, side: float) -> str:
    """The chamfer of one long top edge: a box turned 45 deg about x.

    Its square section has the chamfer line, from the wall at depth ``c`` to the top
    surface ``c`` beside the opening, as one side and reaches away from the slot, into the
    blocks (static geoms may overlap). A box, not a mesh prism: MuJoCo's cylinder-mesh
    contacts gave spurious millimetre penetrations on the prism's faces.
    """
    w, c = p.slot_width_m / 2, p.chamfer_m
    half_x = SLOT_LENGTH_FACTOR * p.peg_diameter_m / 2
    half = c / math.sqrt(2.0)
    q = (math.cos(math.pi / 8), math.sin(math.pi / 8), 0.0, 0.0)
    return (f'<geom name="{name}" type="box" pos="{_fmt((0.0, side * (w + c), -c))}" '
            f'size="{_fmt((half_x, half, half))}" quat="{_fmt(q)}" class="part"/>')


def _part_xml(p: PegSceneParams) -> str:
    """The part's body text (nominal pose)."""
    a, w, c, h = PART_HALF_M, p.slot_width_m / 2, p.chamfer_m, p.depth_m
    lx = SLOT_LENGTH_FACTOR * p.peg_diameter_m / 2
    bottom = -h - PART_BASE_M
    geoms = [
        _box("part_floor", (-a, -a, bottom), (a, a, -h), "part"),
        _box("part_end_xn", (-a, -w, -h), (-lx, w, 0.0), "part"),
        _box("part_end_xp", (lx, -w, -h), (a, w, 0.0), "part"),
    ]
    for name, s in (("left", -1.0), ("right", 1.0)):
        outer, inner = s * a, s * w
        y0, y1 = min(outer, inner), max(outer, inner)
        geoms.append(_box(f"part_{name}", (-a, y0, -h), (a, y1, -c), "part"))
        if c > 0.0:
            yc0, yc1 = (min(outer, s * (w + c)), max(outer, s * (w + c)))
            geoms.append(_box(f"part_{name}_top", (-a, yc0, -c), (a, yc1, 0.0), "part"))
            geoms.append(_chamfer_xml(p, f"chamfer_{name}", s))
        else:
            geoms[-1] = _box(f"part_{name}", (-a, y0, -h), (a, y1, 0.0), "part")
    body = (f'<body name="{PART_BODY}" pos="{_fmt(PART_TOP_NOMINAL_M)}">\n'
            + "\n".join(geoms) + "\n</body>")
    return body



def parts_mjcf(p: PegSceneParams) -> str:
    """The MJCF document of the scene's world: floor, light, the part with its slot."""
    check_dimensions(p)
    body = _part_xml(p)
    classes = ('<default class="part"><geom contype="0" conaffinity="3" '
               'rgba="0.7 0.7 0.75 1"/></default>')
    # a pedestal from the floor to the part's bottom, to look at only (it collides with nothing)
    under = (PART_TOP_NOMINAL_M[2] - p.depth_m - PART_BASE_M) / 2
    pedestal = (f'<geom name="pedestal" type="box" contype="0" conaffinity="0" '
                f'pos="{_fmt((PART_TOP_NOMINAL_M[0], PART_TOP_NOMINAL_M[1], under))}" '
                f'size="{_fmt((PART_HALF_M * 0.8, PART_HALF_M * 0.8, under))}" '
                'rgba="0.45 0.45 0.5 1"/>')
    world = f"""<light pos="0.4 0 1.5" dir="0 0 -1"/>
<geom name="floor" type="plane" size="1 1 0.01" contype="0" conaffinity="1"/>
{pedestal}
{body}"""
    return piece_mjcf("peg_parts", classes, "", world)


def tool_mjcf(p: PegSceneParams) -> str:
    """The MJCF document of the tool: one body ``TOOL_BODY``, its frame the flange's.

    The adapter collides like the arm (bit 0); the peg (bit 1) hangs ``TOOL_LENGTH_M``
    below the flange, turned so its z axis points back up at it.
    """
    adapter_len = TOOL_LENGTH_M - PEG_LENGTH_M
    classes = f"""<default class="adapter"><geom contype="{ARM_COLLISION_BITS[0]}"
 conaffinity="{ARM_COLLISION_BITS[1]}" group="1" rgba="0.6 0.65 0.7 1"/></default>
"""
    return piece_mjcf("peg_tool", classes, "", f"""<body name="{TOOL_BODY}" gravcomp="1">
<geom name="peg_adapter" type="cylinder" size="0.012 {adapter_len / 2:.9g}"
 pos="0 0 {adapter_len / 2:.9g}" mass="0.15" class="adapter"/>
<body name="{PEG_BODY}" pos="0 0 {TOOL_LENGTH_M:.9g}" quat="0 1 0 0" gravcomp="1">
{peg_geom_xml(p)}
</body>
</body>""")


def peg_geom_xml(p: PegSceneParams) -> str:
    """The peg's site and geom in its body (frame at the bottom face's centre, z up the peg)."""
    return f"""<site name="peg_tip" pos="0 0 0" size="0.002"/>
<geom name="{PEG_GEOM}" type="cylinder" size="{p.peg_diameter_m / 2:.9g} {PEG_LENGTH_M / 2:.9g}"
 pos="0 0 {PEG_LENGTH_M / 2:.9g}" mass="{PEG_MASS_KG}" contype="2" conaffinity="0"
 rgba="0.8 0.3 0.1 1"/>"""


def peg_spec(p: PegSceneParams, robot: ArmFile | None = None) -> AssembledScene:
    """The nominal scene of dimensions ``p`` around ``robot`` (None: the built-in arm)."""
    return assemble_scene(prepare_arm(robot), parts_mjcf(p), tool_mjcf(p))


@lru_cache(maxsize=8)
def _base_scene(dims: tuple[float, float, float, float], robot: ArmFile | None,
                stamp: tuple[int, int] | None) -> CompiledScene:
    """Keyed by the dimensions and (``stamp``, :func:`sim.assembly.file_stamp`) the robot
    file's mtime and size."""
    d, c, h, ch = dims
    scene = peg_spec(PegSceneParams(peg_diameter_m=d, clearance_m=c, depth_m=h, chamfer_m=ch),
                     robot)
    return compile_scene(scene, robot, "the peg-in-hole scene")


def build_peg_model(p: PegSceneParams, robot: ArmFile | None = None) -> mujoco.MjModel:
    """A fresh model of the scene with the episode's true part pose and friction.

    Raises :class:`SimError` for impossible dimensions, :class:`RobotModelError` naming
    the robot element at fault.
    """
    check_dimensions(p)
    part_pos = np.array(PART_TOP_NOMINAL_M) + np.array([0.0, p.part_dy_m, p.part_dz_m])
    part_quat = np.array([math.cos(p.part_theta_rad / 2), math.sin(p.part_theta_rad / 2), 0.0,
                          0.0])
    return episode_model(_base_scene(p.dimensions, robot, file_stamp(robot)), PART_BODY,
                         part_pos, part_quat, p.friction)


def nominal_frames() -> dict[str, tuple[FloatArray, FloatArray]]:
    """Nominal world poses (position [m], 3x3 rotation) of the scene frames.

    ``hole``: the centre of the slot's opening on the top surface, z up, x along the slot.
    ``part``: the same pose (the part's body frame).
    """
    p = np.array(PART_TOP_NOMINAL_M)
    return {"hole": (p, np.eye(3)), "part": (p.copy(), np.eye(3))}
