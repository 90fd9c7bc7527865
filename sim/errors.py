"""Errors the simulator raises on purpose.

The simulator cannot know whether a value came from the user's task file: the wiring layer
(``snapfit/episode.py``) turns the errors that a task file caused into positioned task-file
errors (exit 2); any other simulator error is a failure of the simulator (exit 3).
"""

from __future__ import annotations

from dsl.errors import SnapfitError


class SimError(SnapfitError):
    """A simulator model or run is invalid (bad parameters, a model that fails to compile)."""


class SimDivergedError(SimError):
    """The physics diverged: non-finite state or a MuJoCo instability warning.

    ``time_s`` is the simulated time [s] at detection; ``reason`` names the check that fired.
    """

    def __init__(self, time_s: float, reason: str) -> None:
        self.time_s = time_s
        self.reason = reason
        super().__init__(f"simulation diverged at t = {time_s:.4f} s: {reason}")


class RobotModelError(SimError):
    """A robot's MJCF file cannot carry a scene: it fails to load, or lacks what is named.

    ``field`` names the robot description's attribute at fault: ``"mjcf"`` (the file),
    ``"joints"``, ``"flange_site"`` or ``"ft_site"``; the message names the MJCF element.
    """

    def __init__(self, message: str, field: str) -> None:
        self.field = field
        super().__init__(message)


class UnstableGainError(SimError):
    """A joint gain the physics step cannot integrate (``sim.arm_drive``): each of
    ``problems`` names the joint, its gain, the bound and the fix."""

    def __init__(self, problems: list[str]) -> None:
        self.problems = problems
        super().__init__("; ".join(problems))
