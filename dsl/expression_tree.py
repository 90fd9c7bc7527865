"""The typed AST of expressions: output definitions and transition conditions.

Both front ends (YAML strings and the compact ``.task`` syntax) parse expression text
with one Lark grammar (``dsl/expressions.lark``) into these nodes. Nothing here is ever
evaluated as Python: the runtime compiles the tree into closures once, before the run.

Literals carry SI values; ``unit_text`` keeps how the user wrote the unit so that
:meth:`Expr.to_text` prints a faithful, canonical form (that text is what ``check --json``
shows and what the golden files pin).
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Annotated, Literal, Union

from pydantic import BaseModel, ConfigDict, Field

from dsl.errors import SourcePos


class ExprNode(BaseModel):
    """Base of every expression node: frozen, unknown fields rejected, source position kept."""

    model_config = ConfigDict(frozen=True, extra="forbid")
    pos: SourcePos | None = Field(default=None, exclude=True, repr=False)

    def __eq__(self, other: object) -> bool:
        return type(self) is type(other) and self.to_text() == other.to_text()  # type: ignore[attr-defined,unused-ignore]

    def __hash__(self) -> int:
        return hash(self.to_text())

    def to_text(self) -> str:  # pragma: no cover - every subclass overrides
        raise NotImplementedError


def _fmt_number(value: float) -> str:
    text = f"{value:.12g}"
    return text


class Num(ExprNode):
    """A number with an optional unit: ``value_si`` in SI, ``dims`` its dimension exponents."""

    kind: Literal["num"] = "num"
    value_si: float
    unit_text: str = ""
    # Exponents of (length m, mass kg, time s, angle rad).
    dims: tuple[int, int, int, int] = (0, 0, 0, 0)
    # The number as written, in the written unit, so the text form keeps the user's unit.
    written: float | None = None
    # A constant folded from parameters (``push_force + 5 N``): the text it was written as,
    # which the text form keeps (so a written task names its parameters); bracketed where
    # it stands inside arithmetic (``_prec``). See dsl.params.
    source: str | None = None

    def to_text(self) -> str:
        if self.source is not None:
            return self.source
        shown = self.written if self.written is not None else self.value_si
        return f"{_fmt_number(shown)} {self.unit_text}".strip()


class Name(ExprNode):
    """A signal or coordinate name: ``Fz``, ``z``, ``time_in_state``."""

    kind: Literal["name"] = "name"
    id: str

    def to_text(self) -> str:
        return self.id


class Keyword(ExprNode):
    """A keyword argument whose value is a text: ``model="models/snap.json"``.

    The only literal text of the language, and only inside a call: the learned snap test
    names its model file with it (``snap(model="models/snap.json")``, dsl.signal_typing).
    ``pos`` is the position of the quoted text, where a missing file is reported.
    """

    kind: Literal["keyword"] = "keyword"
    name: str
    value: str

    def to_text(self) -> str:
        # JSON's quoting is the grammar's (dsl/expressions.lark, STRING): it reads back.
        # Characters that some readers take for line ends stay escaped.
        quoted = json.dumps(self.value, ensure_ascii=False)
        for ch in ("\x85", "\u2028", "\u2029"):
            quoted = quoted.replace(ch, f"\\u{ord(ch):04x}")
        return f"{self.name}={quoted}"


class Call(ExprNode):
    """A function call: ``abs(Mpsi)``, ``travel(z)``, ``snap(Fz, 8 N, 20 ms)``,
    ``snap(model="models/snap.json")`` (a :class:`Keyword` argument)."""

    kind: Literal["call"] = "call"
    fn: str
    args: tuple[Expr, ...]

    def to_text(self) -> str:
        return f"{self.fn}({', '.join(a.to_text() for a in self.args)})"


_PRECEDENCE = {"or": 1, "and": 2, "not": 3, "cmp": 4, "+": 5, "-": 5, "*": 6, "/": 6, "neg": 7}


def _wrap(node: Expr, parent_prec: int) -> str:
    text = node.to_text()
    return f"({text})" if _prec(node) < parent_prec else text


def _prec(node: Expr) -> int:
    if isinstance(node, Num) and node.source is not None and _compound(node.source):
        return _PRECEDENCE["+"]  # a folded `p + 1 N` is bracketed inside arithmetic
    if isinstance(node, BinOp):
        return _PRECEDENCE[node.op]
    if isinstance(node, BoolOp):
        return _PRECEDENCE[node.op]
    if isinstance(node, Compare):
        return _PRECEDENCE["cmp"]
    if isinstance(node, Not):
        return _PRECEDENCE["not"]
    if isinstance(node, Neg):
        return _PRECEDENCE["neg"]
    return 100


def _compound(text: str) -> bool:
    return text.startswith("-") or any(f" {op} " in text for op in "+-*/")


class Neg(ExprNode):
    """Unary minus."""

    kind: Literal["neg"] = "neg"
    operand: Expr

    def to_text(self) -> str:
        return "-" + _wrap(self.operand, _PRECEDENCE["neg"])


class BinOp(ExprNode):
    """Arithmetic: ``+ - * /``."""

    kind: Literal["binop"] = "binop"
    op: Literal["+", "-", "*", "/"]
    left: Expr
    right: Expr

    def to_text(self) -> str:
        p = _PRECEDENCE[self.op]
        # Left-associative: the right operand of - and / needs brackets at equal precedence.
        right_p = p + 1 if self.op in "-/" else p
        return f"{_wrap(self.left, p)} {self.op} {_wrap(self.right, right_p)}"


class Compare(ExprNode):
    """A comparison of two quantities of the same dimension: ``Fz > 10 N``."""

    kind: Literal["compare"] = "compare"
    op: Literal["<", "<=", ">", ">=", "==", "!="]
    left: Expr
    right: Expr

    def to_text(self) -> str:
        p = _PRECEDENCE["cmp"] + 1
        return f"{_wrap(self.left, p)} {self.op} {_wrap(self.right, p)}"


class BoolOp(ExprNode):
    """``and`` / ``or`` over two or more conditions."""

    kind: Literal["boolop"] = "boolop"
    op: Literal["and", "or"]
    operands: tuple[Expr, ...]

    def to_text(self) -> str:
        p = _PRECEDENCE[self.op]
        return f" {self.op} ".join(_wrap(o, p + 1) for o in self.operands)


class Not(ExprNode):
    """Logical negation."""

    kind: Literal["not"] = "not"
    operand: Expr

    def to_text(self) -> str:
        return "not " + _wrap(self.operand, _PRECEDENCE["not"])


Expr = Annotated[
    Union[Num, Name, Call, Keyword, Neg, BinOp, Compare, BoolOp, Not],  # noqa: UP007
    Field(discriminator="kind"),
]

for _cls in (Call, Neg, BinOp, Compare, BoolOp, Not):
    _cls.model_rebuild()


def children(e: Expr) -> tuple[Expr, ...]:
    """The direct sub-expressions of ``e``, left to right (none for a leaf)."""
    if isinstance(e, Neg | Not):
        return (e.operand,)
    if isinstance(e, BinOp | Compare):
        return (e.left, e.right)
    if isinstance(e, BoolOp):
        return e.operands
    if isinstance(e, Call):
        return e.args
    return ()


def walk(e: Expr) -> Iterator[Expr]:
    """``e`` and every sub-expression of it, depth first, parents before children."""
    yield e
    for c in children(e):
        yield from walk(c)
