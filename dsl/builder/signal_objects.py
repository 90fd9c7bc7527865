"""Signals and conditions as Python objects whose operators build ``dsl.expression_tree`` nodes.

``Fz > 10 * N`` is a :class:`Condition` holding ``Compare(">", Name("Fz"), Num(10 N))``;
``&``, ``|`` and ``~`` join conditions (Python's ``and``/``or``/``not`` cannot be
overloaded, so a condition refuses to be used as a bool). Nothing is evaluated here: the
nodes are the same ones a task file's text parses into, typed later by ``dsl.check``.

Every node keeps the caller's line as ``pos``. Where both sides' dimensions are known (a
force signal against a length) the mismatch is raised at once, as :class:`DimensionError`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Literal, TypeVar

from dsl.builder.caller import caller_pos
from dsl.builder.quantities import DimensionError, Quantity, Unit, as_quantity, example
from dsl.dimension_rules import TypeProblem, arith_dims, compare_dims, same_dims, snap_dims
from dsl.errors import SourcePos
from dsl.expression_tree import BinOp, BoolOp, Call, Compare, Expr, Keyword, Name, Neg, Not, Num
from dsl.units import DIMENSIONLESS, FORCE, TIME, TORQUE, Dims, div

T = TypeVar("T")


def _rule(check: Callable[..., T], *args: object) -> T:
    """A dimension rule of ``dsl.signal_typing`` (the one set both syntaxes use), its
    problem raised at the caller's line as a DimensionError."""
    try:
        return check(*args)
    except TypeProblem as p:
        raise DimensionError(p.message, p.hint) from None

CompareOp = Literal["<", "<=", ">", ">=", "==", "!="]
_FLIPPED: dict[CompareOp, CompareOp] = {"<": ">", "<=": ">=", ">": "<", ">=": "<=",
                                        "==": "==", "!=": "!="}
_BOOL_HINT = ("use & | ~ to join conditions, not and/or/not, and put each comparison in "
              "parentheses: (Fz > 3 * N) & (z < 1 * mm)")


def _stamped(node: Expr, pos: SourcePos | None) -> Expr:
    """``node`` with ``pos`` where it has none (module-level signals such as ``Fz``)."""
    return node if node.pos is not None or pos is None else node.model_copy(update={"pos": pos})


def _num(q: Quantity, pos: SourcePos | None) -> Num:
    if q.expr is not None:  # a parameter expression: folded, its text kept
        return Num(value_si=float(q.value_si), dims=q.dims, source=q.expr.to_text(), pos=pos)
    return Num(value_si=q.value_si, unit_text=q.unit_text, dims=q.dims, written=q.written,
               pos=pos)


# The operator methods, one line each in the classes: ``a + b`` calls ``a._arith("+", b,
# False)``, ``2 + a`` calls ``a._arith("+", 2, True)``. Each is called straight from the
# user's expression, so ``caller_pos`` inside finds the user's line as before.
def _arith_method(op: Literal["+", "-", "*", "/"], swap: bool) -> Callable[[Signal, object],
                                                                           Signal]:
    def method(self: Signal, other: object) -> Signal:
        return self._arith(op, other, swap)
    return method


def _compare_method(op: CompareOp) -> Callable[[Signal, object], Condition]:
    def method(self: Signal, other: object) -> Condition:
        return self._compare(op, other)
    return method


def _join_method(op: Literal["and", "or"], swap: bool) -> Callable[[Condition, object],
                                                                   Condition]:
    def method(self: Condition, other: object) -> Condition:
        return self._join(op, other, swap)
    return method


class Signal:
    """A quantity-valued expression: an output, a force, a time, or arithmetic of them.

    ``dims`` is its dimension where known now (None for an output not yet declared; the
    task's check types it at ``build()``).
    """

    __hash__ = None  # type: ignore[assignment]  # == builds a condition, so no hashing

    def __init__(self, node: Expr, dims: Dims | None = None) -> None:
        self.node = node
        self.dims = dims

    def __repr__(self) -> str:
        return f"Signal({self.node.to_text()})"

    def __bool__(self) -> bool:
        raise TypeError(f"'{self.node.to_text()}' is a signal, not a truth value; compare it, "
                        "e.g. Fz > 5 * N")

    # --- arithmetic --------------------------------------------------------------------------

    def _arith(self, op: Literal["+", "-", "*", "/"], other: object, swap: bool) -> Signal:
        pos = caller_pos()
        rhs = _operand(other, pos)
        left, right = (rhs, self._part(pos)) if swap else (self._part(pos), rhs)
        node = BinOp(op=op, left=left.node, right=right.node, pos=pos)
        return Signal(node, _arith_dims(op, left, right, node))

    def _part(self, pos: SourcePos | None) -> Signal:
        return Signal(_stamped(self.node, pos), self.dims)

    __add__ = _arith_method("+", swap=False)
    __radd__ = _arith_method("+", swap=True)
    __sub__ = _arith_method("-", swap=False)
    __rsub__ = _arith_method("-", swap=True)
    __mul__ = _arith_method("*", swap=False)
    __rmul__ = _arith_method("*", swap=True)
    __truediv__ = _arith_method("/", swap=False)
    __rtruediv__ = _arith_method("/", swap=True)

    def __neg__(self) -> Signal:
        pos = caller_pos()
        return Signal(Neg(operand=_stamped(self.node, pos), pos=pos), self.dims)

    def __abs__(self) -> Signal:
        pos = caller_pos()
        return Signal(Call(fn="abs", args=(_stamped(self.node, pos),), pos=pos), self.dims)

    # --- comparisons -------------------------------------------------------------------------

    def _compare(self, op: CompareOp, other: object) -> Condition:
        pos = caller_pos()
        rhs = _operand(other, pos)
        node = Compare(op=op, left=_stamped(self.node, pos), right=rhs.node, pos=pos)
        _check_compare(self, rhs, node)
        return Condition(node)

    __lt__ = _compare_method("<")
    __le__ = _compare_method("<=")
    __gt__ = _compare_method(">")
    __ge__ = _compare_method(">=")
    __eq__ = _compare_method("==")  # type: ignore[assignment]
    __ne__ = _compare_method("!=")  # type: ignore[assignment]

    # ``3 * N & z`` is what ``Fz > 3 * N & z < 1 * mm`` parses to: say how to write it.
    def __and__(self, other: object) -> Condition:
        raise TypeError(f"'&' joins conditions; '{self.node.to_text()}' is a signal: "
                        f"{_BOOL_HINT}")

    __rand__ = __or__ = __ror__ = __and__


class Condition:
    """A true-or-false expression: a comparison, ``snap(...)``, or conditions joined."""

    __hash__ = None  # type: ignore[assignment]

    def __init__(self, node: Expr) -> None:
        self.node = node

    def to_text(self) -> str:
        """The condition as a task file writes it: ``"Fz > 10 N"``."""
        return self.node.to_text()

    def __repr__(self) -> str:
        return f"Condition({self.to_text()})"

    def __bool__(self) -> bool:
        raise TypeError(f"'{self.to_text()}' is a condition of the task, not a Python truth "
                        f"value: {_BOOL_HINT}")

    def _join(self, op: Literal["and", "or"], other: object, swap: bool) -> Condition:
        if not isinstance(other, Condition):
            raise TypeError(f"'{'&' if op == 'and' else '|'}' joins conditions; got "
                            f"{_describe(other)}: {_BOOL_HINT}")
        first, second = (other, self) if swap else (self, other)
        operands: list[Expr] = []
        for c in (first, second):
            # a & b & c is one "and" of three, as the text "a and b and c" parses.
            if isinstance(c.node, BoolOp) and c.node.op == op:
                operands.extend(c.node.operands)
            else:
                operands.append(c.node)
        return Condition(BoolOp(op=op, operands=tuple(operands), pos=caller_pos()))

    __and__ = _join_method("and", swap=False)
    __rand__ = _join_method("and", swap=True)
    __or__ = _join_method("or", swap=False)
    __ror__ = _join_method("or", swap=True)

    def __invert__(self) -> Condition:
        return Condition(Not(operand=self.node, pos=caller_pos()))


def _describe(value: object) -> str:
    if isinstance(value, Signal):
        return f"the signal '{value.node.to_text()}'"
    if isinstance(value, bool):
        return f"the Python bool {value}"
    return f"{type(value).__name__} {value!r}"


def _operand(value: object, pos: SourcePos | None) -> Signal:
    """A Signal for the other side of an operator: a signal, a quantity or a bare number."""
    if isinstance(value, Signal):
        return value._part(pos)
    if isinstance(value, Condition):
        raise TypeError(f"'{value.to_text()}' is a condition, not a quantity")
    q = as_quantity(value, "the other operand")
    return Signal(_num(q, pos), q.dims)


def _arith_dims(op: str, a: Signal, b: Signal, node: BinOp) -> Dims | None:
    if a.dims is None or b.dims is None:
        return None  # an output not declared yet: typed by the task's check at build()
    dims: Dims = _rule(arith_dims, node, a.dims, b.dims)
    return dims


def _check_compare(left: Signal, right: Signal, node: Compare) -> None:
    if left.dims is not None and right.dims is not None:
        _rule(compare_dims, node, left.dims, right.dims, example)


# --- named signals and functions ------------------------------------------------------------


def signal(name: str, dims: Dims | None = None) -> Signal:
    """The signal or coordinate ``name`` (``"time"``, ``"z"``); ``dims`` if known."""
    return Signal(Name(id=name, pos=caller_pos()), dims)


def _output_name(out: object, fn: str) -> str:
    if isinstance(out, str):
        return out
    if isinstance(out, Signal) and isinstance(out.node, Name):
        return out.node.id
    raise TypeError(f"{fn}() takes an output or its name, e.g. {fn}('z'); got {_describe(out)}")


def _out_dims(out: object) -> Dims | None:
    return out.dims if isinstance(out, Signal) else None


# Named F and M, not force/moment: F("z") is the paper's F_z, and StateBuilder.force is the
# force-control constraint, a different thing.
def F(out: Signal | str) -> Signal:
    """The contact force along a length output [N]: ``F("z")`` is the signal ``Fz``."""
    return Signal(Name(id=f"F{_output_name(out, 'F')}", pos=caller_pos()), FORCE)


def M(out: Signal | str) -> Signal:
    """The moment about an angle output [N m]: ``M("psi")`` is the signal ``Mpsi``."""
    return Signal(Name(id=f"M{_output_name(out, 'M')}", pos=caller_pos()), TORQUE)


def _output_call(fn: str, out: Signal | str) -> Signal:
    pos = caller_pos()
    name = Name(id=_output_name(out, fn), pos=pos)
    return Signal(Call(fn=fn, args=(name,), pos=pos), _out_dims(out))


def error(out: Signal | str) -> Signal:
    """Setpoint minus value of a position or hold output (same unit as the output)."""
    return _output_call("error", out)


def travel(out: Signal | str) -> Signal:
    """How far ``out`` has moved since the state was entered (same unit as the output)."""
    return _output_call("travel", out)


def rate(out: Signal | str) -> Signal:
    """How fast ``out`` changes, per second (over the last 10 ms: runtime.motion)."""
    pos = caller_pos()
    name = Name(id=_output_name(out, "rate"), pos=pos)
    dims = _out_dims(out)
    return Signal(Call(fn="rate", args=(name,), pos=pos),
                  None if dims is None else div(dims, TIME))


def stalled(out: Signal | str, bound: Quantity, time: Quantity) -> Condition:
    """True when ``abs(rate(out)) < bound`` has held for ``time`` in this state."""
    pos = caller_pos()
    b, t = as_quantity(bound, "the bound of stalled()"), as_quantity(time, "the time of "
                                                                          "stalled()")
    name = Name(id=_output_name(out, "stalled"), pos=pos)
    return Condition(Call(fn="stalled", args=(name, _num(b, pos), _num(t, pos)), pos=pos))


def entries(state: object) -> Signal:
    """How many times ``state`` (its name or handle) has been entered in this run."""
    pos = caller_pos()
    name = state if isinstance(state, str) else getattr(state, "name", None)
    if not isinstance(name, str):
        raise TypeError(f"entries() takes a state or its name; got {_describe(state)}")
    return Signal(Call(fn="entries", args=(Name(id=name, pos=pos),), pos=pos), DIMENSIONLESS)


def _min_max(fn: str, a: object, b: object) -> Signal:
    pos = caller_pos()
    left, right = _operand(a, pos), _operand(b, pos)
    node = Call(fn=fn, args=(left.node, right.node), pos=pos)
    if left.dims is not None and right.dims is not None:
        _rule(same_dims, node, left.dims, right.dims)
    return Signal(node, left.dims if left.dims is not None else right.dims)


def minimum(a: Signal | Quantity, b: Signal | Quantity) -> Signal:
    """The smaller of two quantities of one dimension (the task language's ``min``)."""
    return _min_max("min", a, b)


def maximum(a: Signal | Quantity, b: Signal | Quantity) -> Signal:
    """The larger of two quantities of one dimension (the task language's ``max``)."""
    return _min_max("max", a, b)


def snap(watched: Signal | None = None, drop: Quantity | None = None,
         window: Quantity | None = None, *, model: str | None = None) -> Condition:
    """True when ``watched`` (a force or torque) fell by more than ``drop`` within ``window``.

    ``snap(Fz, 8 * N, 20 * ms)``: the force drop of a latch snapping home.
    ``snap(model="models/snap.json")``: the learned snap test of a model file (made by
    ``assembly-run learn snap``, docs/learning.md); a relative path is taken from the
    folder of the script that builds the task (of the task file, once saved and loaded).
    """
    pos = caller_pos()
    if model is not None:
        if watched is not None or drop is not None or window is not None:
            raise TypeError("snap(model=...) takes the model file alone; the threshold test "
                            "is snap(signal, drop, window)")
        if not isinstance(model, str) or not model.strip():
            raise TypeError(f"the model of snap() is the path of a model file, e.g. "
                            f"snap(model=\"models/snap.json\"); got {_describe(model)}")
        return Condition(Call(fn="snap", args=(Keyword(name="model", value=model, pos=pos),),
                              pos=pos))
    if not isinstance(watched, Signal):
        raise TypeError(f"snap() watches a force or torque signal, e.g. Fz; got "
                        f"{_describe(watched)}")
    if drop is None or window is None:
        raise TypeError("snap(signal, drop, window) needs the drop and the window, e.g. "
                        "snap(Fz, 8 * N, 20 * ms), or a model file: snap(model=\"...\")")
    d, w = as_quantity(drop, "the drop of snap()"), as_quantity(window, "the window of snap()")
    args = (_stamped(watched.node, pos), _num(d, pos), _num(w, pos))
    call = Call(fn="snap", args=args, pos=pos)
    _rule(snap_dims, call, watched.dims, d.dims, w.dims)
    return Condition(call)


def as_condition(value: object, what: str) -> Condition:
    """``value`` if it is a Condition; a clear TypeError for a bool, a signal or text."""
    if isinstance(value, Condition):
        return value
    extra = (" (a string is never parsed here: build the condition from signals, e.g. "
             "Fz > 5 * N)" if isinstance(value, str) else "")
    raise TypeError(f"{what} must be a condition such as Fz > 5 * N; got "
                    f"{_describe(value)}{extra}")


# Signals every task has, and the forces of the usual six outputs x y z phi theta psi.
time_in_state = Signal(Name(id="time_in_state"), TIME)
Fx, Fy, Fz = (Signal(Name(id=f"F{a}"), FORCE) for a in "xyz")
Mphi, Mtheta, Mpsi = (Signal(Name(id=f"M{a}"), TORQUE) for a in ("phi", "theta", "psi"))

__all__ = [
    "Condition", "F", "Fx", "Fy", "Fz", "M", "Mphi", "Mpsi", "Mtheta", "Signal", "Unit",
    "as_condition", "entries", "error", "maximum", "minimum", "rate", "signal", "snap", "stalled",
    "time_in_state", "travel",
]
