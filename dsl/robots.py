"""The built-in robots as a task file names them: joint names and the two sites a task uses.

This is the language's side of a built-in arm (what ``robot ur5e`` means in a task file:
which joints it has and what its flange and F/T sensor sites are called). The simulator
builds the arm's MJCF from the same names (``sim.ur5e``), so a task written against the
built-in arm and the arm the simulator builds cannot disagree.
"""

from __future__ import annotations

UR5E_JOINT_NAMES: tuple[str, ...] = (
    "shoulder_pan",
    "shoulder_lift",
    "elbow",
    "wrist_1",
    "wrist_2",
    "wrist_3",
)
"""Joint names of the built-in UR5e-class arm, base to flange."""

UR5E_FLANGE_SITE = "flange"
"""The flange site of the built-in arm (the tool mounting face)."""

UR5E_FT_SITE = "ft_sensor"
"""The site of the built-in arm's wrist force/torque sensor."""

FLANGE_ROLE = "flange"
"""What a task's ``frame o2 = robot flange`` may always say: the robot's flange by its role,
whatever the arm file calls it (``robot.flange``), so a new arm changes only the robot
section."""

__all__ = ["FLANGE_ROLE", "UR5E_FLANGE_SITE", "UR5E_FT_SITE", "UR5E_JOINT_NAMES"]
