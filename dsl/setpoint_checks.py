"""Checks of setpoints that change: expressions read every tick and the search patterns.

A setpoint expression (``move y by 1 mm/s * time_in_state``) must have the dimension its
mode gives the output (``dsl.signal_typing.constraint_dims``); a ``spiral`` needs two
distinct length outputs, its partner not constrained again in the state; a ``wiggle``
acts on a length or an angle output.
"""

from __future__ import annotations

from dsl import model as m
from dsl.control_modes import SpiralMode, WiggleMode
from dsl.dimension_rules import BOOL, TypeProblem
from dsl.errors import Diagnostic
from dsl.signal_typing import Context, constraint_dims, infer, output_dims, signal_dims
from dsl.units import ANGLE, LENGTH, dims_words

_KEY = {"position": "position", "velocity": "velocity", "force": "force"}


def setpoint_diagnostics(task: m.Task, signals: dict[str, tuple[int, int, int, int]] | None = None
                         ) -> list[Diagnostic]:
    """Every problem of the varying setpoints and patterns of ``task``'s states."""
    outs = output_dims(task)
    ctx = Context(signals if signals is not None else signal_dims(task), outs,
                  params=tuple(task.params))
    found: list[Diagnostic] = []
    for sname, state in task.states.items():
        for out, c in state.constraints.items():
            path = f"states.{sname}.constraints.{out}"
            if out not in outs:
                continue  # an unknown output is reported on its own
            expr = getattr(c, "expr", None)
            if expr is not None:
                key = _KEY[c.mode]
                want = constraint_dims(c.mode, key, outs[out])
                try:
                    got = infer(expr, ctx)
                except TypeProblem as p:
                    found.append(p.diagnostic(f"{path}.{key}"))
                    continue
                if want is not None and got != want:
                    what = "a condition" if got == BOOL else dims_words(got)
                    found.append(Diagnostic(
                        f"the {c.mode} setpoint of '{out}' must be {dims_words(want)}; "
                        f"'{expr.to_text()}' is {what}", expr.pos or c.pos,
                        key_path=f"{path}.{key}"))
            if isinstance(c, SpiralMode):
                found += _spiral(sname, state, out, c, outs, path)
            if isinstance(c, WiggleMode) and outs[out] not in (LENGTH, ANGLE):
                found.append(Diagnostic(f"a wiggle needs a length or angle output; '{out}' is "
                                        f"{dims_words(outs[out])}", c.pos, key_path=path))
    return found


def _spiral(sname: str, state: m.State, out: str, c: SpiralMode,
            outs: dict[str, tuple[int, int, int, int]], path: str) -> list[Diagnostic]:
    if c.partner == out:
        return [Diagnostic(f"a spiral runs in the plane of two outputs; '{out}' is given "
                           "twice", c.pos, key_path=path)]
    if c.partner not in outs:
        return [Diagnostic(f"unknown output '{c.partner}' for the spiral of '{out}'; outputs "
                           f"are {', '.join(outs)}", c.pos, key_path=path)]
    if c.partner in state.constraints:
        return [Diagnostic(f"'{c.partner}' is constrained twice in state '{sname}': by the "
                           f"spiral of '{out}' and by its own constraint", c.pos,
                           key_path=path)]
    bad = [o for o in (out, c.partner) if outs[o] != LENGTH]
    if bad:
        return [Diagnostic(f"a spiral moves two length outputs; '{bad[0]}' is "
                           f"{dims_words(outs[bad[0]])}", c.pos, key_path=path)]
    return []
