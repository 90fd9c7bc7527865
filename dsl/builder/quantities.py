"""Physical quantities for tasks built in Python: ``5 * mm``, ``-40 * mm_s``, ``0.5 * mm_s / N``.

A :class:`Unit` is a scale to SI, a dimension (the ``dsl.units`` exponent tuple of length,
mass, time, angle) and its text; the named units below are read from their text by
``dsl.units.parse_unit``, the task files' unit reader, so both know one set of units, and
products and quotients combine dimensions with ``dsl.units.mul``/``div``. A number times
a unit is a :class:`Quantity`, which keeps the number as written and the unit, so that a
condition built from it reads as the user wrote it (``Fz > 10 N``) and its SI value is
computed exactly as a task file's ``"10 N"`` is. Adding or comparing quantities of
different dimensions raises :class:`DimensionError` at the line that did it; the rules
of signals (``Fz > 10 * mm``) are ``dsl.dimension_rules``', applied as each operator runs.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import total_ordering

from dsl.builder.caller import caller_pos, diagnostic
from dsl.errors import TaskFileError
from dsl.expression_tree import BinOp, Expr, Name, Neg, Num
from dsl.fields import Q, Sourced
from dsl.units import (
    DIMENSIONLESS,
    Dims,
    UnitError,
    dims_noun,
    dims_words,
    div,
    mul,
    parse_quantity,
    parse_unit,
)

Number = int | float


class DimensionError(TaskFileError, TypeError):
    """A quantity of the wrong dimension, or a number without a unit, in code.

    A :class:`~dsl.errors.TaskFileError` with one diagnostic at the caller's line, and a
    ``TypeError``, as Python raises for other operands that do not fit.
    """

    def __init__(self, message: str, hint: str = "") -> None:
        super().__init__([diagnostic(message, caller_pos(), hint=hint)])


def _wrap_divisor(text: str) -> str:
    # "deg/s" / "N m" must read "deg/s/(N m)": units are read left to right.
    return f"({text})" if any(c in text for c in " /*") else text


@dataclass(frozen=True)
class Unit:
    """A unit: ``scale`` to SI, dimension ``dims``, and ``text`` as a task file writes it."""

    scale: float
    """What one of the unit is in SI (``mm``: 0.001)."""
    dims: Dims
    text: str

    def inverse(self) -> Unit:
        return Unit(1.0 / self.scale, div(DIMENSIONLESS, self.dims),
                    f"/{_wrap_divisor(self.text)}")

    def __mul__(self, other: Unit | Number) -> Unit | Quantity:
        if isinstance(other, Unit):
            text = f"{self.text} {other.text}".strip()
            return Unit(self.scale * other.scale, mul(self.dims, other.dims), text)
        if isinstance(other, int | float):
            return Quantity(float(other), self)
        return NotImplemented

    def __rmul__(self, number: Number) -> Quantity:
        if isinstance(number, int | float):
            return Quantity(float(number), self)
        return NotImplemented

    def __truediv__(self, other: Unit) -> Unit:
        if isinstance(other, Unit):
            if not self.text:
                return other.inverse()
            return Unit(self.scale / other.scale, div(self.dims, other.dims),
                        f"{self.text}/{_wrap_divisor(other.text)}")
        return NotImplemented

    def __rtruediv__(self, number: Number) -> Quantity:
        if isinstance(number, int | float):
            return Quantity(float(number), self.inverse())
        return NotImplemented

    def __str__(self) -> str:
        return self.text


ONE = Unit(1.0, DIMENSIONLESS, "")


def _unit(text: str) -> Unit:
    """The unit of a task file's unit text, ``"mm/s"``, as dsl.units reads it."""
    scale, dims = parse_unit(text)
    return Unit(scale, dims, text)


m, mm, rad, deg, N, Nm, s, ms = map(_unit, ("m", "mm", "rad", "deg", "N", "N m", "s", "ms"))
m_s, mm_s, rad_s, deg_s = map(_unit, ("m/s", "mm/s", "rad/s", "deg/s"))

# Each unit's name in Python by the text a task file writes it with: "mm/s" -> mm_s.
_PYTHON_NAME = {u.text: name for name, u in (
    ("m", m), ("mm", mm), ("rad", rad), ("deg", deg), ("N", N), ("Nm", Nm), ("s", s),
    ("ms", ms), ("m_s", m_s), ("mm_s", mm_s), ("rad_s", rad_s), ("deg_s", deg_s))}

# The units a hint names, readable ones first: '10 * N', '8 / s', '0.5 * mm_s / N'.
_HINT_UNITS = {"mm": mm, "deg": deg, "N": N, "Nm": Nm, "s": s, "mm_s": mm_s, "deg_s": deg_s}


def _spelling(dims: Dims) -> tuple[str, float] | None:
    """How a quantity of ``dims`` is written in Python (``"* mm_s"``) and that unit's SI
    scale, found by the dimension rules from the named units (one, its inverse, or one
    over another); None for a dimension none of them spells."""
    spellings = [(f"* {a}", u.dims, u.scale) for a, u in _HINT_UNITS.items()]
    spellings += [(f"/ {a}", div(DIMENSIONLESS, u.dims), 1 / u.scale)
                  for a, u in _HINT_UNITS.items()]
    spellings += [(f"* {a} / {b}", div(u.dims, v.dims), u.scale / v.scale)
                  for a, u in _HINT_UNITS.items() for b, v in _HINT_UNITS.items() if a != b]
    return next(((text, scale) for text, d, scale in spellings if d == dims), None)


def example(number: float, dims: Dims) -> str:
    """``"10 * N"``: ``number`` written as a quantity of ``dims`` in Python."""
    spelled = _spelling(dims)
    return f"{number:g} {spelled[0] if spelled else ''}".strip()


def not_a_quantity(value: object, what: str) -> str:
    """Why ``value`` is no quantity, for ``what``: a task file's text (``"-5 mm/s"``) is
    shown as Python writes it (``-5 * mm_s``); anything else gets the general form."""
    if isinstance(value, str):
        try:
            q = parse_quantity(value)
        except UnitError:
            q = None
        spelled = _spelling(q.dims) if q is not None and q.dims != DIMENSIONLESS else None
        if q is not None and q.unit_text in _PYTHON_NAME:  # the unit as the user wrote it
            code = f"{q.written:g} * {_PYTHON_NAME[q.unit_text]}"
        elif q is not None and spelled is not None:
            code = f"{q.value_si / spelled[1]:g} {spelled[0]}"
        else:
            code = None
        if code is not None:
            return f"{what} must be a quantity, not the text {value!r}: in Python, write {code}"
        return (f"{what} must be a quantity, not the text {value!r}: in Python a quantity is "
                f"a number times a unit, such as 5 * mm or -8 * mm_s")
    return (f"{what} must be a quantity such as 5 * mm or -8 * mm_s, got "
            f"{type(value).__name__}")


@total_ordering
@dataclass(frozen=True, eq=False)
class Quantity:
    """A number as written and its unit. ``value_si`` is ``written * unit.scale``.

    A parameter (``t.param("push_force", 25 * N)``) and arithmetic on one carry ``expr``,
    the expression as a task file writes it, and ``folded_si``, its value folded as
    ``dsl.params`` folds that text; ``value_si`` is then a :class:`dsl.fields.Sourced`
    float, so the model keeps the expression and ``save()`` writes the names.
    """

    written: float
    unit: Unit
    expr: Expr | None = None
    folded_si: float | None = None

    @property
    def value_si(self) -> float:
        if self.expr is not None and self.folded_si is not None:
            return Sourced(self.folded_si, self.expr.to_text())
        return self.written * self.unit.scale

    def _node(self) -> Expr:
        if self.expr is not None:
            return self.expr
        return Num(value_si=self.value_si, unit_text=self.unit.text, dims=self.dims,
                   written=self.written)

    def _combined(self, op: str, other: Quantity, plain: Quantity) -> Quantity:
        """``plain`` (the result computed on written numbers) with the expression of
        ``self op other`` when either names a parameter, folded in SI as dsl.params does."""
        if self.expr is None and other.expr is None:
            return plain
        a, b = float(self.value_si), float(other.value_si)
        folded = {"+": a + b, "-": a - b, "*": a * b, "/": a / b if b else 0.0}[op]
        node = BinOp(op=op, left=self._node(), right=other._node())  # type: ignore[arg-type]
        return Quantity(plain.written, plain.unit, node, folded)

    @property
    def dims(self) -> Dims:
        return self.unit.dims

    @property
    def unit_text(self) -> str:
        return self.unit.text

    def to(self, unit: Unit) -> float:
        """The value in ``unit`` (``(5 * mm).to(m) == 0.005``); the dimensions must agree."""
        _same_dims(self, _as_quantity(unit), "convert", "to")
        return self.value_si / unit.scale

    # --- arithmetic ------------------------------------------------------------------------

    def _sum(self, other: object, sign: int, verb: str) -> Quantity:
        q = _as_quantity(other)
        op = "+" if sign > 0 else "-"
        _same_dims(self, q, verb, op)
        plain = Quantity(self.written + sign * float(q.value_si) / self.unit.scale, self.unit)
        return self._combined(op, q, plain)

    def __add__(self, other: Quantity | Number) -> Quantity:
        return self._sum(other, 1, "add")

    def __radd__(self, other: Number) -> Quantity:
        return _as_quantity(other)._sum(self, 1, "add")

    def __sub__(self, other: Quantity | Number) -> Quantity:
        return self._sum(other, -1, "subtract")

    def __rsub__(self, other: Number) -> Quantity:
        return _as_quantity(other)._sum(self, -1, "subtract")

    def __mul__(self, other: Quantity | Unit | Number) -> Quantity:
        if isinstance(other, int | float):
            return self._combined("*", _as_quantity(other),
                                  Quantity(self.written * other, self.unit))
        if isinstance(other, Unit):
            if self.expr is not None:
                raise DimensionError(f"a parameter expression takes quantities, not a bare "
                                     f"unit: write {self} * (1 * {other})")
            return Quantity(self.written, self.unit * other)  # type: ignore[arg-type]
        if isinstance(other, Quantity):
            return self._combined("*", other, Quantity(
                self.written * other.written, self.unit * other.unit))  # type: ignore[arg-type]
        return NotImplemented

    def __rmul__(self, other: Number) -> Quantity:
        if isinstance(other, int | float):
            return _as_quantity(other)._combined("*", self,
                                                 Quantity(self.written * other, self.unit))
        return NotImplemented

    def __truediv__(self, other: Quantity | Unit | Number) -> Quantity:
        if isinstance(other, int | float):
            return self._combined("/", _as_quantity(other),
                                  Quantity(self.written / other, self.unit))
        if isinstance(other, Unit):
            if self.expr is not None:
                raise DimensionError(f"a parameter expression takes quantities, not a bare "
                                     f"unit: write {self} / (1 * {other})")
            return Quantity(self.written, self.unit / other)
        if isinstance(other, Quantity):
            return self._combined("/", other, Quantity(self.written / other.written,
                                                       self.unit / other.unit))
        return NotImplemented

    def __rtruediv__(self, other: Number) -> Quantity:
        if isinstance(other, int | float):
            return _as_quantity(other)._combined(
                "/", self, Quantity(other / self.written, self.unit.inverse()))
        return NotImplemented

    def __neg__(self) -> Quantity:
        if self.expr is not None:
            return Quantity(-self.written, self.unit, Neg(operand=self.expr),
                            -float(self.value_si))
        return Quantity(-self.written, self.unit)

    def __pos__(self) -> Quantity:
        return self

    def __abs__(self) -> Quantity:
        return Quantity(abs(self.written), self.unit)

    # --- comparison of two quantities (a signal on either side builds a condition) --------

    def _key(self, other: object, verb: str) -> tuple[float, float] | None:
        if not isinstance(other, Quantity | int | float):
            return None
        q = _as_quantity(other)
        _same_dims(self, q, verb, "and")
        return self.value_si, q.value_si

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Quantity):
            return NotImplemented
        return self.dims == other.dims and self.value_si == other.value_si

    def __hash__(self) -> int:
        return hash((self.dims, self.value_si))

    def __lt__(self, other: object) -> bool:
        # <=, > and >= follow from < and == (functools.total_ordering).
        k = self._key(other, "compare")
        return NotImplemented if k is None else k[0] < k[1]

    def __str__(self) -> str:
        if self.expr is not None:
            return self.expr.to_text()
        return f"{self.written:g} {self.unit.text}".strip()

    def __repr__(self) -> str:
        return f"Quantity({self})"


def parameter(name: str, value: Quantity) -> Quantity:
    """The quantity a parameter ``name`` stands for: ``value``, written as its name."""
    return Quantity(value.written, value.unit, Name(id=name), float(value.value_si))


def _as_quantity(value: object) -> Quantity:
    if isinstance(value, Quantity):
        return value
    if isinstance(value, Unit):
        return Quantity(1.0, value)
    if isinstance(value, int | float) and not isinstance(value, bool):
        return Quantity(float(value), ONE)
    raise TypeError(not_a_quantity(value, "the value"))


def _same_dims(a: Quantity, b: Quantity, verb: str, op: str) -> None:
    """Raise DimensionError unless ``a`` and ``b`` have one dimension (``op`` joins them)."""
    if a.dims != b.dims:
        joiner = {"add": "to", "subtract": "from", "convert": "to"}.get(verb, "with")
        first, second = (b, a) if verb in ("add", "subtract") else (a, b)
        raise DimensionError(f"cannot {verb} {dims_words(first.dims)} {joiner} "
                             f"{dims_words(second.dims)}: {a} {op} {b}")


def si(value: object, dims: Dims, what: str) -> float:
    """The SI value of ``value``, which must be a quantity of dimension ``dims``.

    ``what`` names it in the message (``"the timeout of state 'push'"``). A bare number is
    a missing unit, even where it would be SI already: numbers that matter carry units.
    """
    if isinstance(value, Quantity):
        if value.dims != dims:
            raise DimensionError(f"{what} must be {dims_words(dims)}, got "
                                 f"{dims_words(value.dims)} ({value})")
        return value.value_si
    if isinstance(value, int | float) and not isinstance(value, bool) and dims != DIMENSIONLESS:
        raise DimensionError(f"missing unit: {what} is {dims_noun(dims)}; give the number a "
                             f"unit, e.g. {example(value, dims)}")
    if isinstance(value, int | float) and not isinstance(value, bool):
        return float(value)
    if isinstance(value, str):
        raise DimensionError(not_a_quantity(value, what))
    raise DimensionError(f"{what} must be {dims_words(dims)}, got {type(value).__name__}")


class RangeError(TaskFileError, ValueError):
    """A quantity outside its field's range (``dsl.fields.Q``), or not finite, in code."""

    def __init__(self, message: str) -> None:
        super().__init__([diagnostic(message, caller_pos())])


def si_of(value: object, field: Q) -> float:
    """The SI value of ``value`` for the model field ``field``: its dimension (unless the
    output's) and its range, with the messages the task files give."""
    if field.dims is None:
        v = as_quantity(value, field.what).value_si
    else:
        v = si(value, field.dims, field.what)
    why = field.problem(v, str(value))
    if why is not None:
        raise RangeError(why)
    return v


def as_quantity(value: object, what: str) -> Quantity:
    """``value`` as a Quantity (a bare number is dimensionless); anything else is an error."""
    if isinstance(value, Quantity | Unit) or (
            isinstance(value, int | float) and not isinstance(value, bool)):
        return _as_quantity(value)
    raise DimensionError(not_a_quantity(value, what))


__all__ = [
    "ONE", "DimensionError", "N", "Nm", "Quantity", "Unit", "deg", "deg_s", "m", "m_s", "mm",
    "mm_s", "ms", "parameter", "rad", "rad_s", "s", "si",
]
