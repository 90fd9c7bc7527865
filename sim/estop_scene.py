"""The e-stop scene: an arm holds a switch and pushes it into a snap latch.

This module is what the scene is: its dimensions, names, per-episode parameters, home poses
and nominal frames. The MuJoCo model built from them (the MJCF of the parts and the tool,
put around the arm, and each episode's model) is :mod:`sim.estop_model`.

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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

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
    check_slot(slot)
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


def check_slot(slot: int) -> None:
    """:class:`SimError` unless ``slot`` is one of the scene's slots (1..5)."""
    if not 1 <= slot <= N_SLOTS:
        raise SimError(f"unknown slot {slot}; slots are 1, 2, 3, 4, 5")


def nominal_frames(slot: int) -> dict[str, tuple[FloatArray, FloatArray]]:
    """Nominal world poses (position [m], 3x3 rotation) of ``box``, ``slot``, ``slot_1..5``.

    Each slot frame sits at the centre of the opening on the top surface, z up, x along the
    row of slots, y across. ``slot`` is the chosen one.
    """
    check_slot(slot)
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
