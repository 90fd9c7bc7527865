"""Errors of the runtime: safety aborts and conditions that cannot be compiled."""

from __future__ import annotations

from dsl.errors import SnapfitError


class SafetyAbort(SnapfitError):
    """The run stopped the robot because a safety limit was passed.

    ``limit`` names the limit (``max_force``, ``max_torque``, ``euler_singularity``,
    ``diverged``), ``measured`` and ``threshold`` are the values in ``unit``.
    """

    def __init__(self, limit: str, measured: float, threshold: float, unit: str,
                 state: str, time_s: float) -> None:
        self.limit = limit
        self.measured = measured
        self.threshold = threshold
        self.unit = unit
        self.state = state
        self.time_s = time_s
        super().__init__(
            f"safety stop in state '{state}' at t = {time_s:.3f} s: {limit} "
            f"(measured {measured:.4g} {unit}, limit {threshold:.4g} {unit})")


class ConditionError(SnapfitError):
    """A condition names a signal or function the runtime does not provide."""
