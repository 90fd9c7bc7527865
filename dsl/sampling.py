"""A learned model's sample period as a whole number of the robot's control periods.

A model learned from series sampled every ``spacing_s`` (a snap model's window, an
observation model's element series) can only be watched by a robot whose control period
divides that spacing: the runtime takes every k-th tick. Anything else would sample the
series at another rate than the model was fitted at, so it is refused, not rounded.
"""

from __future__ import annotations

TOLERANCE_PERIODS = 1e-6
"""How far from a whole number of control periods a spacing may be (float noise)."""

MAX_PERIODS = 10_000
"""The longest spacing, in control periods: a window of a few samples then still fits in
a run (1e308 s overflowed the rounding; 1e6 s asked for a buffer of 238 GiB)."""


def whole_periods(spacing_s: float, period_s: float) -> int | None:
    """``spacing_s`` [s] in control periods of ``period_s`` [s]: the whole number k, from 1
    to :data:`MAX_PERIODS`, with ``k * period_s == spacing_s`` (to
    :data:`TOLERANCE_PERIODS`), else None (NaN and infinity included)."""
    steps = spacing_s / period_s
    if not 0.5 <= steps <= MAX_PERIODS + 0.5:  # False for NaN
        return None
    k = round(steps)
    return k if abs(steps - k) <= TOLERANCE_PERIODS else None


def spacing_words(spacing_s: float) -> str:
    """A spacing [s] as the messages show it: ms below a second, else s (1e308 s in ms
    would print as inf)."""
    return f"{spacing_s * 1e3:g} ms" if abs(spacing_s) < 1.0 else f"{spacing_s:g} s"


def periods_words(period_s: float) -> str:
    """How the messages say what a spacing must be, for the robot's ``period_s`` [s]."""
    return (f"a whole number, from 1 to {MAX_PERIODS:,}, of the robot's control periods "
            f"({period_s * 1e3:g} ms)")


__all__ = ["MAX_PERIODS", "TOLERANCE_PERIODS", "periods_words", "spacing_words",
           "whole_periods"]
