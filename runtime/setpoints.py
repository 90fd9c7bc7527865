"""Setpoints that change during a state, recomputed before every tick.

``solver.varying`` lists them per state; a :class:`SetpointDriver` compiles each into a
closure once (before the run) and, every tick, writes the state's changing setpoints into
the tick's own law buffers (``y_ref``, ``ff``, ``f_d``), so the fused CasADi tick is the
same function for every task. Cost: one closure call per changing setpoint and tick (a few
microseconds: docs/language.md, "Setpoints that change").

The spiral is Archimedean, ``r = pitch * angle / (2 pi)``, run at a constant speed along
its path: ``angle(t) = sqrt(4 pi speed t / pitch)`` (arc length ~ pitch angle^2 / (4 pi)),
so ``r(t) = sqrt(pitch speed t / pi)``, out to ``radius`` at ``t = pi radius^2 /
(pitch speed)``, then round that circle at the same speed. Its velocity, fed forward, is
the path's tangent scaled to ``speed`` (the exact rate of ``r`` is unbounded at the
centre, where the first turn is infinitely small).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from runtime.conditions import compile_value
from runtime.signal_buffer import SignalBuffer
from solver.varying import VaryingSetpoint

Update = Callable[[float], None]


def spiral_point(t_s: float, pitch_m: float, speed_m_s: float, radius_m: float
                 ) -> tuple[float, float, float, float]:
    """The spiral's offset from its centre and its velocity at ``t_s`` into the state:
    ``(dx, dy, vx, vy)`` [m, m/s]."""
    t_full = math.pi * radius_m * radius_m / (pitch_m * speed_m_s)
    if t_s < t_full:
        angle = math.sqrt(4.0 * math.pi * speed_m_s * t_s / pitch_m)
        r = pitch_m * angle / (2.0 * math.pi)
        radial = 1.0 / angle if angle > 0.0 else 1.0  # dr/dt over speed
    else:
        angle = 2.0 * math.pi * radius_m / pitch_m + speed_m_s * (t_s - t_full) / radius_m
        r = radius_m
        radial = 0.0
    c, s = math.cos(angle), math.sin(angle)
    tx, ty = radial * c - s, radial * s + c
    scale = speed_m_s / math.hypot(tx, ty)
    return r * c, r * s, tx * scale, ty * scale


class SetpointDriver:
    """The changing setpoints of one state, written into the tick's buffers."""

    def __init__(self, varying: tuple[VaryingSetpoint, ...], signals: SignalBuffer,
                 period_s: float, y_ref: np.ndarray, ff: np.ndarray, f_d: np.ndarray) -> None:
        self._updates = [self._compile(v, signals, period_s, y_ref, ff, f_d) for v in varying]

    def __bool__(self) -> bool:
        return bool(self._updates)

    def update(self, t_in_state_s: float) -> None:
        """Write every changing setpoint for ``t_in_state_s`` [s] into the state."""
        for fn in self._updates:
            fn(t_in_state_s)

    @staticmethod
    def _compile(v: VaryingSetpoint, signals: SignalBuffer, period_s: float, y_ref: np.ndarray,
                 ff: np.ndarray, f_d: np.ndarray) -> Update:
        i, y0 = v.index, signals.y_entry
        if v.kind == "spiral":
            j = v.partner
            pitch, speed, radius = v.params

            def spiral(t: float) -> None:
                dx, dy, vx, vy = spiral_point(t, pitch, speed, radius)
                y_ref[i] = y0.item(i) + dx
                y_ref[j] = y0.item(j) + dy
                ff[i] = vx
                ff[j] = vy
            return spiral
        if v.kind == "wiggle":
            amplitude, frequency = v.params
            omega = 2.0 * math.pi * frequency

            def wiggle(t: float) -> None:
                y_ref[i] = y0.item(i) + amplitude * math.sin(omega * t)
                ff[i] = amplitude * omega * math.cos(omega * t)
            return wiggle
        assert v.expr is not None
        value = compile_value(v.expr, signals, period_s)
        if v.kind == "y_ref":
            def absolute(_: float) -> None:
                y_ref[i] = value()
            return absolute
        if v.kind == "y_ref_entry":
            def relative(_: float) -> None:
                y_ref[i] = y0.item(i) + value()
            return relative
        target = ff if v.kind == "ff" else f_d

        def direct(_: float) -> None:
            target[i] = value()
        return direct
