"""Velocity signals: ``rate(out)`` and ``stalled(out, bound, time)``.

The rate of an output is its change over the last :data:`RATE_WINDOW_S` (a difference of
the measured outputs, kept in a ring of ticks), so one noisy tick does not make a motion;
it lags the true rate by half the window. ``stalled`` holds when ``abs(rate(out))`` has
stayed below ``bound`` for ``time`` in the current state (the count starts again at every
state entry, like the snap detector, so a search that has only just started is never
stalled). The ring is kept only when a task reads a rate (:func:`reads_rate`): others pay
nothing per tick.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable

import numpy as np

from dsl.expression_tree import Call, Expr, walk

RATE_WINDOW_S = 0.010
"""The window of ``rate(out)`` [s]: 10 ticks at 1 kHz."""

Value = Callable[[], float]


def reads_rate(exprs: Iterable[Expr]) -> bool:
    """True when any of ``exprs`` calls ``rate`` or ``stalled``."""
    return any(_reads(e) for e in exprs)


def _reads(e: Expr) -> bool:
    return any(isinstance(n, Call) and n.fn in ("rate", "stalled") for n in walk(e))


class RateTracker:
    """``rate`` [unit/s] of every output, from a ring of the last outputs."""

    def __init__(self, y: np.ndarray, rate: np.ndarray, period_s: float) -> None:
        self._y = y
        self._rate = rate
        self._n = max(round(RATE_WINDOW_S / period_s), 1)
        self._ring = np.zeros((self._n, y.size))
        self._k = 0
        self._span_s = self._n * period_s

    def start(self) -> None:
        """Fill the ring with the current outputs: the run starts at rest."""
        self._ring[:] = self._y
        self._rate[:] = 0.0

    def update(self) -> None:
        """After the tick: the outputs' change over the window, per second."""
        row = self._ring[self._k]
        np.subtract(self._y, row, out=self._rate)
        self._rate /= self._span_s
        row[:] = self._y
        self._k = (self._k + 1) % self._n


class StallDetector:
    """``stalled(out, bound, time)``: ``abs(rate) < bound`` for ``ticks`` ticks on end."""

    def __init__(self, rate: Value, bound: Value, ticks: int) -> None:
        self.rate = rate
        self.bound = bound
        self.ticks = max(int(ticks), 1)
        self._still = 0

    def reset(self) -> None:
        self._still = 0

    def update(self) -> None:
        self._still = self._still + 1 if abs(self.rate()) < self.bound() else 0

    def fired(self) -> bool:
        return self._still >= self.ticks


def stall_ticks(time_s: float, period_s: float) -> int:
    """How many control ticks ``time_s`` is (at least one)."""
    return max(math.ceil(time_s / period_s - 1e-9), 1)
