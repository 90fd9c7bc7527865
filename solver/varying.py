"""Setpoints that change during a state: what the runtime recomputes every tick.

A constant setpoint is set once, at state entry, in the tick's law parameters
(``solver.compile.StateLaw``). A setpoint written as an expression of signals, and the
search patterns (spiral, wiggle), are listed here per state instead; the runtime
(``runtime.setpoints``) writes them into the same parameter buffers (``y_ref``, ``ff``,
``f_d``) before each tick, so the fused tick itself is unchanged.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

from dsl.control_modes import (
    Constraint,
    ForceMode,
    PositionMode,
    SpiralMode,
    VelocityMode,
    WiggleMode,
)
from dsl.expression_tree import Expr

Kind = Literal["y_ref", "y_ref_entry", "ff", "f_d", "spiral", "wiggle"]


@dataclass(frozen=True)
class VaryingSetpoint:
    """One output's (a spiral: two outputs') setpoint that the runtime updates every tick.

    ``kind``: ``y_ref`` (an absolute position), ``y_ref_entry`` (relative to the entry
    value), ``ff`` (a velocity), ``f_d`` (a force) from ``expr``; ``spiral`` (``params``:
    pitch [m], speed [m/s], radius [m]; ``partner``: the second output's index) and
    ``wiggle`` (``params``: amplitude [m or rad], frequency [Hz]).
    """

    kind: Kind
    index: int
    expr: Expr | None = None
    partner: int = -1
    params: tuple[float, ...] = ()


def varying_setpoints(constraints: Mapping[str, Constraint],
                      outputs: tuple[str, ...]) -> tuple[VaryingSetpoint, ...]:
    """The setpoints of one state that change while it lasts, in output order."""
    found: list[VaryingSetpoint] = []
    for i, name in enumerate(outputs):
        c = constraints.get(name)
        if isinstance(c, PositionMode) and c.expr is not None:
            found.append(VaryingSetpoint("y_ref_entry" if c.relative else "y_ref", i, c.expr))
        elif isinstance(c, VelocityMode) and c.expr is not None:
            found.append(VaryingSetpoint("ff", i, c.expr))
        elif isinstance(c, ForceMode) and c.expr is not None:
            found.append(VaryingSetpoint("f_d", i, c.expr))
        elif isinstance(c, SpiralMode):
            found.append(VaryingSetpoint("spiral", i, partner=outputs.index(c.partner),
                                         params=(c.pitch_m, c.speed_m_s, c.radius_m)))
        elif isinstance(c, WiggleMode):
            found.append(VaryingSetpoint("wiggle", i, params=(c.amplitude_si, c.frequency_hz)))
    return tuple(found)
