"""A learned model's sample period as a whole number of the robot's control periods.

A model learned from series sampled every ``spacing_s`` (a snap model's window, an
observation model's element series) can only be watched by a robot whose control period
divides that spacing: the runtime takes every k-th tick. Anything else would sample the
series at another rate than the model was fitted at, so it is refused, not rounded.
"""

from __future__ import annotations

TOLERANCE_PERIODS = 1e-6
"""How far from a whole number of control periods a spacing may be (float noise)."""


def whole_periods(spacing_s: float, period_s: float) -> int | None:
    """``spacing_s`` [s] in control periods of ``period_s`` [s]: the whole number k >= 1
    with ``k * period_s == spacing_s`` (to :data:`TOLERANCE_PERIODS`), else None."""
    steps = spacing_s / period_s
    k = round(steps)
    return k if k >= 1 and abs(steps - k) <= TOLERANCE_PERIODS else None


__all__ = ["TOLERANCE_PERIODS", "whole_periods"]
