"""Compile condition ASTs (``dsl.expression_tree``) into closures, once, before the run.

A compiled condition is a zero-argument callable reading
:class:`runtime.signal_buffer.SignalBuffer`. No text is interpreted per tick and nothing
is ever ``eval``-ed. Every tick evaluates the active state's conditions, so the closures
are lean: signals are read as Python floats (``ndarray.item``; arithmetic on numpy scalars
costs several times more per operation, for the same IEEE results), a comparison with a
number holds the number, and ``and``/``or`` nest short-circuit closures instead of running
a generator. Stateful detectors (the threshold snap detector, the learned snap test of
``snap(model="...")``) keep their history in a :class:`StatefulDetector` that the executor
updates every tick and resets at every state entry.
"""

from __future__ import annotations

import operator
from collections import deque
from collections.abc import Callable, Mapping
from typing import Protocol

import numpy as np

from dsl.expression_tree import BinOp, BoolOp, Call, Compare, Expr, Name, Neg, Not, Num
from dsl.signal_typing import snap_model_path
from learn.snap_model import SnapModel
from runtime.errors import ConditionError
from runtime.motion import StallDetector, stall_ticks
from runtime.signal_buffer import SignalBuffer
from runtime.snap_models import model_detector

Value = Callable[[], float]
Cond = Callable[[], bool]

_CMP: dict[str, Callable[[float, float], bool]] = {
    "<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge,
    "==": operator.eq, "!=": operator.ne,
}
_ARITH: dict[str, Callable[[float, float], float]] = {
    # np.divide: x / 0 gives inf or nan (and a warning), as numpy scalars did, not an error.
    "+": operator.add, "-": operator.sub, "*": operator.mul, "/": np.divide,
}


class StatefulDetector(Protocol):
    """A detector with history: updated once a tick, reset at state entry, then asked."""

    def reset(self) -> None: ...

    def update(self) -> None: ...

    def fired(self) -> bool: ...


class Detector:
    """Threshold snap detector: the signal fell by more than ``drop`` within ``window_ticks``.

    Keeps a monotonic deque of (tick, value) so the window maximum costs O(1) per tick.
    """

    def __init__(self, source: Value, drop: float, window_ticks: int) -> None:
        self.source = source
        self.drop = drop
        self.window_ticks = max(int(window_ticks), 1)
        self._maxq: deque[tuple[int, float]] = deque()
        self._tick = 0

    def reset(self) -> None:
        self._maxq.clear()
        self._tick = 0

    def update(self) -> None:
        """Push this tick's value (called once per tick by the executor)."""
        v = float(self.source())
        q = self._maxq
        while q and q[-1][1] <= v:
            q.pop()
        q.append((self._tick, v))
        while q[0][0] <= self._tick - self.window_ticks:
            q.popleft()
        self._last = v
        self._tick += 1

    def fired(self) -> bool:
        return bool(self._maxq) and self._maxq[0][1] - self._last > self.drop


class CompiledCondition:
    """A condition closure plus the detectors it owns (updated every tick).

    ``readings``: each side of each comparison that is not a plain number, with a closure
    reading its value, so that a transition can say what tripped it (``run --step``);
    read only when the condition fires, never per tick."""

    def __init__(self, expr: Expr, fn: Cond, detectors: list[StatefulDetector],
                 readings: list[tuple[Expr, Value]] | None = None) -> None:
        self.expr = expr
        self.text = expr.to_text()
        self.fn = fn
        self.detectors = detectors
        self.readings = readings or []

    def read(self) -> tuple[tuple[Expr, float], ...]:
        """The values of the compared quantities now [SI]."""
        return tuple((e, float(v())) for e, v in self.readings)


def _compared(e: Expr) -> list[Expr]:
    """The non-number sides of the comparisons in ``e``, in the order written."""
    if isinstance(e, Compare):
        return [side for side in (e.left, e.right) if not isinstance(side, Num)]
    if isinstance(e, BoolOp):
        return [x for op in e.operands for x in _compared(op)]
    if isinstance(e, Not):
        return _compared(e.operand)
    return []


def compile_condition(expr: Expr, signals: SignalBuffer, period_s: float,
                      snap_models: Mapping[str, SnapModel] | None = None) -> CompiledCondition:
    """Compile a boolean expression into a closure over ``signals``.

    ``snap_models``: the models of ``snap(model="...")`` by the path as written, read and
    checked before (:func:`runtime.snap_models.load_snap_models`)."""
    detectors: list[StatefulDetector] = []
    fn = _bool(expr, signals, period_s, detectors, snap_models or {})
    readings = [(side, _value(side, signals, period_s, [])) for side in _compared(expr)]
    return CompiledCondition(expr, fn, detectors, readings)


def compile_value(expr: Expr, signals: SignalBuffer, period_s: float) -> Value:
    """Compile a quantity expression (a setpoint that reads signals) into a closure."""
    return _value(expr, signals, period_s, [])


def _signal(name: str, signals: SignalBuffer) -> Value:
    if name not in signals.index:
        raise ConditionError(
            f"unknown signal '{name}'; signals are {', '.join(signals.names())}")
    kind, i = signals.index[name]
    arr = signals.array(kind)
    return lambda: arr.item(i)


def _output_index(e: Expr, signals: SignalBuffer, fn: str) -> int:
    if not isinstance(e, Name) or e.id not in signals.output_names:
        raise ConditionError(f"{fn}() takes an output name; outputs are "
                             f"{', '.join(signals.output_names)}")
    return signals.output_names.index(e.id)


def _value(e: Expr, s: SignalBuffer, period_s: float, dets: list[StatefulDetector]) -> Value:
    if isinstance(e, Num):
        v = e.value_si
        return lambda: v
    if isinstance(e, Name):
        return _signal(e.id, s)
    if isinstance(e, Neg):
        f = _value(e.operand, s, period_s, dets)
        return lambda: -f()
    if isinstance(e, BinOp):
        a, b = _value(e.left, s, period_s, dets), _value(e.right, s, period_s, dets)
        op = _ARITH[e.op]
        return lambda: op(a(), b())
    if isinstance(e, Call):
        if e.fn == "abs" and len(e.args) == 1:
            f = _value(e.args[0], s, period_s, dets)
            return lambda: abs(f())
        if e.fn in ("min", "max") and len(e.args) == 2:
            a, b = (_value(x, s, period_s, dets) for x in e.args)
            pick = min if e.fn == "min" else max
            return lambda: pick(a(), b())
        if e.fn == "travel" and len(e.args) == 1:
            i = _output_index(e.args[0], s, "travel")
            y, y0 = s.y, s.y_entry
            return lambda: y.item(i) - y0.item(i)
        if e.fn == "entries" and len(e.args) == 1:
            arg = e.args[0]
            if not isinstance(arg, Name) or arg.id not in s.state_names:
                raise ConditionError(f"entries() takes a state name; states are "
                                     f"{', '.join(s.state_names)}")
            k, counts = s.state_names.index(arg.id), s.entries
            return lambda: counts.item(k)
        if e.fn == "rate" and len(e.args) == 1:
            i = _output_index(e.args[0], s, "rate")
            rate = s.y_rate
            return lambda: rate.item(i)
        if e.fn == "error" and len(e.args) == 1:
            i = _output_index(e.args[0], s, "error")
            y, ref = s.y, s.y_ref
            return lambda: ref.item(i) - y.item(i)
    raise ConditionError(f"'{e.to_text()}' is not a value the runtime can compute")


def _and(p: Cond, q: Cond) -> Cond:
    return lambda: p() and q()


def _or(p: Cond, q: Cond) -> Cond:
    return lambda: p() or q()


def _bool(e: Expr, s: SignalBuffer, period_s: float, dets: list[StatefulDetector],
          models: Mapping[str, SnapModel]) -> Cond:
    if isinstance(e, Compare):
        a = _value(e.left, s, period_s, dets)
        op = _CMP[e.op]
        if isinstance(e.right, Num):  # the common `Fz > 3 N`: no call for the constant
            v = e.right.value_si
            return lambda: op(a(), v)
        b = _value(e.right, s, period_s, dets)
        return lambda: bool(op(a(), b()))
    if isinstance(e, BoolOp):
        parts = [_bool(x, s, period_s, dets, models) for x in e.operands]
        both = _and if e.op == "and" else _or
        cond = parts[-1]
        for p in reversed(parts[:-1]):
            cond = both(p, cond)
        return cond
    if isinstance(e, Not):
        f = _bool(e.operand, s, period_s, dets, models)
        return lambda: not f()
    kw = snap_model_path(e) if isinstance(e, Call) else None
    if kw is not None:
        if kw.value not in models:
            raise ConditionError(f"snap model '{kw.value}' was not loaded before the run")
        learned = model_detector(models[kw.value], s, period_s)
        dets.append(learned)
        return learned.fired
    if isinstance(e, Call) and e.fn == "snap" and len(e.args) == 3:
        source = _value(e.args[0], s, period_s, dets)
        drop, window = e.args[1], e.args[2]
        if not isinstance(drop, Num) or not isinstance(window, Num):
            raise ConditionError("snap(signal, drop, window) takes two numbers with units")
        det = Detector(source, drop.value_si, int(np.ceil(window.value_si / period_s)))
        dets.append(det)
        return det.fired
    if isinstance(e, Call) and e.fn == "stalled" and len(e.args) == 3:
        rate = _value(Call(fn="rate", args=e.args[:1]), s, period_s, dets)
        bound = _value(e.args[1], s, period_s, dets)
        window = e.args[2]
        if not isinstance(window, Num):
            raise ConditionError("stalled(out, bound, time) takes a time with a unit")
        stall = StallDetector(rate, bound, stall_ticks(window.value_si, period_s))
        dets.append(stall)
        return stall.fired
    raise ConditionError(f"'{e.to_text()}' is not a condition (true or false)")
