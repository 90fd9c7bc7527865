"""Errors the simulator raises on purpose."""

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
