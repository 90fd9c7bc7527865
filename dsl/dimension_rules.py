"""The types of expressions and the dimension rules that combine them.

An expression is a quantity of a dimension (``dsl.units``) or a condition (:data:`BOOL`).
``+``/``-`` need one dimension, ``*``/``/`` multiply and divide dimensions, a comparison
needs two quantities of one dimension. The rules are shared by the static typing of task
text (``dsl.signal_typing``) and the builder (``dsl.builder``), which applies them to
Python operators as they are called; each raises :class:`TypeProblem`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Literal, Union

from dsl.errors import Diagnostic, SourcePos
from dsl.expression_tree import BinOp, Call, Compare, Num
from dsl.units import (
    DIMENSIONLESS,
    FORCE,
    TIME,
    TORQUE,
    Dims,
    dims_noun,
    dims_unit,
    dims_words,
    div,
    format_quantity,
    mul,
)

BOOL: Literal["bool"] = "bool"
ExprType = Union[Dims, Literal["bool"]]  # noqa: UP007


class TypeProblem(Exception):
    """Internal: one typing problem, with the node where it was found."""

    def __init__(self, message: str, pos: SourcePos | None, hint: str = "") -> None:
        super().__init__(message)
        self.message = message
        self.pos = pos
        self.hint = hint

    def diagnostic(self, key_path: str = "") -> Diagnostic:
        return Diagnostic(self.message, self.pos, key_path=key_path, hint=self.hint)


def type_words(t: ExprType) -> str:
    """``"a condition"``, or the words of a dimension (``"a force [N]"``)."""
    return "a condition" if t == BOOL else dims_words(t)


def mismatch_text(e: BinOp | Compare, left: ExprType, right: ExprType) -> str:
    """``"'z + Fz' adds a force [N] to a length [m]"``: two sides of unlike types."""
    verb = {"+": "adds", "-": "subtracts"}.get(e.op, "compares")
    joiner = {"+": "to", "-": "from"}.get(e.op, "with")
    first, second = (right, left) if e.op in "+-" else (left, right)
    return f"'{e.to_text()}' {verb} {type_words(first)} {joiner} {type_words(second)}"


def text_example(number: float, dims: Dims) -> str:
    """``"10 N"``: how a task file writes ``number`` as a quantity of ``dims``."""
    return f"{format_quantity(number, DIMENSIONLESS)} {dims_unit(dims)}"


# --- the dimension rules, shared with the builder (dsl.builder), which applies them to
# --- Python operators as they are called. Each raises TypeProblem.


def arith_dims(e: BinOp, left: Dims, right: Dims) -> Dims:
    """``+``/``-`` need one dimension; ``*``/``/`` multiply and divide dimensions."""
    if e.op in "+-":
        if left != right:
            raise TypeProblem(mismatch_text(e, left, right), e.pos)
        return left
    return mul(left, right) if e.op == "*" else div(left, right)


def compare_dims(e: Compare, left: ExprType, right: ExprType,
                 example: Callable[[float, Dims], str] = text_example) -> None:
    """Both sides of a comparison have one dimension. ``Fz > 10`` is a missing unit, its
    hint spelt by ``example`` (the builder spells it in Python: ``10 * N``)."""
    if BOOL in (left, right):
        raise TypeProblem(f"'{e.op}' compares quantities; '{e.to_text()}' compares "
                          f"{type_words(left)} with {type_words(right)}", e.pos)
    if left == right:
        return
    for quantity, number, t in ((e.left, e.right, left), (e.right, e.left, right)):
        if (isinstance(number, Num) and number.dims == DIMENSIONLESS and t != BOOL
                and t != DIMENSIONLESS):
            raise TypeProblem(
                f"{quantity.to_text()} is {dims_noun(t)}; give the number a unit, e.g. "
                f"{example(number.value_si, t)}", number.pos)
    raise TypeProblem(mismatch_text(e, left, right), e.pos)


def same_dims(call: Call, a: Dims, b: Dims) -> Dims:
    """``min(a, b)`` / ``max(a, b)``: one dimension."""
    if a != b:
        raise TypeProblem(f"'{call.to_text()}' mixes {dims_words(a)} and {dims_words(b)}",
                          call.pos)
    return a


def snap_dims(call: Call, signal: Dims | None, drop: Dims, window: Dims) -> None:
    """``snap(F, drop, window)``: a force or torque, a drop like it, a time window
    (``signal`` None: not known yet, checked later)."""
    if signal is not None and signal not in (FORCE, TORQUE):
        raise TypeProblem(f"snap() watches a force or a torque; '{call.args[0].to_text()}' is "
                          f"{dims_words(signal)}", call.args[0].pos)
    if signal is not None and drop != signal:
        raise TypeProblem(f"the drop of snap() must be {dims_words(signal)} like "
                          f"'{call.args[0].to_text()}'; got {dims_words(drop)}", call.args[1].pos)
    if window != TIME:
        raise TypeProblem(f"the window of snap() is a time [s]; got {dims_words(window)}",
                          call.args[2].pos)
