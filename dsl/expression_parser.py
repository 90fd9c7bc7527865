"""Expression text -> :mod:`dsl.expression_tree` AST, with positions and plain error messages.

The grammar is ``dsl/expressions.lark`` (package data), compiled once, on first use. No
text is ever evaluated: the parser builds a tree, and :mod:`dsl.signal_typing` types it.

Every function takes ``start``, the file position of the text's first character, so the
nodes and the errors point into the task file. A YAML front end passes the position of a
quoted scalar one column after its opening quote.
"""

from __future__ import annotations

import functools
import json
import math
import re
from dataclasses import dataclass
from importlib import resources
from typing import Any

from lark import Lark, Token, Transformer, Tree, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken, VisitError
from lark.tree import Meta

from dsl.errors import Diagnostic, SourcePos, TaskFileError
from dsl.expression_tree import BinOp, BoolOp, Call, Compare, Expr, Keyword, Name, Neg, Not, Num
from dsl.limits import MAX_EXPRESSION_DEPTH
from dsl.parser_cache import ParserSpec, cached_parser
from dsl.units import UnitError, non_ascii_sign, normalize_unit_text, parse_unit


def parser_spec() -> ParserSpec:
    """How the expressions' parser is built: LALR, three start rules."""
    text = resources.files("dsl").joinpath("expressions.lark").read_text(encoding="utf-8")
    options: dict[str, object] = {"parser": "lalr",
                                  "start": ["expression", "transition", "timeout"],
                                  "propagate_positions": True, "maybe_placeholders": True}
    return ParserSpec("expressions", (text,), options, lambda: Lark(text, **options))


@functools.cache
def _parser() -> Lark:
    """The expressions' parser, from the cache folder's tables (:mod:`dsl.parser_cache`)."""
    return cached_parser(parser_spec())


@dataclass(frozen=True)
class Target:
    """The state named after ``->``, with its position."""

    name: str
    pos: SourcePos


class _Locator:
    """Maps (line, column) inside the text to a file position."""

    def __init__(self, start: SourcePos | None) -> None:
        self.start = start or SourcePos("<text>", 1, 1)

    def at(self, line: int, col: int) -> SourcePos:
        if line == 1:
            return SourcePos(self.start.file, self.start.line, self.start.col + col - 1)
        return SourcePos(self.start.file, self.start.line + line - 1, col)

    def tok(self, token: Token) -> SourcePos:
        return self.at(token.line or 1, token.column or 1)

    def meta(self, meta: Meta) -> SourcePos:
        return self.at(getattr(meta, "line", 1), getattr(meta, "column", 1))


class _ToAst(Transformer[Token, Any]):
    def __init__(self, loc: _Locator) -> None:
        super().__init__()
        self.loc = loc

    def expression(self, children: list[Any]) -> Expr:
        return children[0]

    def transition(self, children: list[Any]) -> tuple[Expr, Target]:
        return children[0], Target(str(children[1]), self.loc.tok(children[1]))

    def timeout(self, children: list[Any]) -> tuple[Expr, Target]:
        return children[0], Target(str(children[1]), self.loc.tok(children[1]))

    @v_args(meta=True)
    def or_expr(self, meta: Meta, children: list[Expr]) -> Expr:
        return BoolOp(op="or", operands=tuple(children), pos=self.loc.meta(meta))

    @v_args(meta=True)
    def and_expr(self, meta: Meta, children: list[Expr]) -> Expr:
        return BoolOp(op="and", operands=tuple(children), pos=self.loc.meta(meta))

    @v_args(meta=True)
    def not_(self, meta: Meta, children: list[Expr]) -> Expr:
        return Not(operand=children[0], pos=self.loc.meta(meta))

    def comparison(self, children: list[Any]) -> Expr:
        left, op, right = children
        return Compare(op=str(op), left=left, right=right,  # type: ignore[arg-type]
                       pos=self.loc.tok(op))

    def _fold(self, children: list[Any]) -> Expr:
        node: Expr = children[0]
        for op, right in zip(children[1::2], children[2::2], strict=True):
            node = BinOp(op=str(op), left=node, right=right,  # type: ignore[arg-type]
                         pos=self.loc.tok(op))
        return node

    def sum(self, children: list[Any]) -> Expr:
        return self._fold(children)

    def product(self, children: list[Any]) -> Expr:
        return self._fold(children)

    def neg(self, children: list[Any]) -> Expr:
        return Neg(operand=children[1], pos=self.loc.tok(children[0]))

    def name(self, children: list[Token]) -> Expr:
        return Name(id=str(children[0]), pos=self.loc.tok(children[0]))

    def call(self, children: list[Any]) -> Expr:
        fn = children[0]
        args = tuple(a for a in children[1:] if a is not None)
        return Call(fn=str(fn), args=args, pos=self.loc.tok(fn))

    def keyword(self, children: list[Token]) -> Keyword:
        name, quoted = children
        at = self.loc.tok(quoted)
        try:
            value = json.loads(str(quoted))
        except json.JSONDecodeError as e:
            raise _Fail(f"invalid text: {e.msg.lower()}",
                        SourcePos(at.file, at.line, at.col + e.pos),
                        hint='inside "...", write \\" for a quote and \\\\ for a backslash'
                        ) from e
        return Keyword(name=str(name), value=str(value), pos=at)

    def quantity(self, children: list[Token | None]) -> Num:
        number, unit = children
        assert number is not None
        written = float(number)
        unit_text = "" if unit is None else normalize_unit_text(str(unit))
        try:
            scale, dims = parse_unit(unit_text)
        except UnitError as e:
            assert unit is not None
            at = self.loc.tok(unit)
            raise _Fail(e.message, SourcePos(at.file, at.line, at.col + e.offset)) from e
        if not math.isfinite(written * scale):
            # 1e999 is infinity to float(): a comparison with it would silently never hold.
            raise _Fail(f"{number}{' ' + unit_text if unit_text else ''} is out of range; a "
                        "quantity is a finite number", self.loc.tok(number))
        return Num(
            value_si=written * scale, unit_text=unit_text, dims=dims, written=written,
            pos=self.loc.tok(number),
        )


class _Fail(Exception):
    """Internal: a message and a position, turned into a TaskFileError at the API edge."""

    def __init__(self, message: str, pos: SourcePos, hint: str = "") -> None:
        super().__init__(message)
        self.message = message
        self.pos = pos
        self.hint = hint


# Terminal names as a person reads them, for "expected ..." lists.
_READABLE = {
    "NAME": "a name",
    "NUMBER": "a number",
    "UNIT": "a unit",
    "CMP_OP": "a comparison (< <= > >= == !=)",
    "PLUS": "'+'",
    "MINUS": "'-'",
    "STAR": "'*'",
    "SLASH": "'/'",
    "_LPAR": "'('",
    "_RPAR": "')'",
    "_COMMA": "','",
    "_KW_EQ": "'='",
    "STRING": "a text in double quotes",
    "_ARROW": "'->'",
    "_AND": "'and'",
    "_OR": "'or'",
    "_NOT": "'not'",
    "$END": "the end of the text",
}

# Operators from other languages, with what to write instead.
_FOREIGN = {
    "=": "'=' is not an operator here; write '==' to test equality",
    "&": "write 'and' to join conditions",
    "|": "write 'or' to join conditions",
    "!": "write 'not' to negate a condition",
}

_TRAILING_OP = re.compile(r"(->|\band|\bor|\bnot|<=|>=|==|!=|[<>+\-*/,])\s*$")

_FORM = {
    "expression": "an expression",
    "transition": "a transition, written 'CONDITION -> STATE'",
    "timeout": "a timeout, written 'TIME -> STATE', e.g. '3 s -> failed'",
}


def _expected(names: set[str]) -> str:
    words = sorted({_READABLE.get(n, n) for n in names})
    return ", ".join(words)


def _check_parens(text: str, loc: _Locator) -> None:
    opened: list[int] = []
    quoted, escaped = False, False
    for i, ch in enumerate(text):
        if quoted:  # a bracket inside a model path's "..." is no bracket
            quoted = escaped or ch != '"'
            escaped = not escaped and ch == "\\"
            continue
        if ch == '"':
            quoted = True
        elif ch == "(":
            opened.append(i)
        elif ch == ")":
            if not opened:
                raise _Fail("')' has no matching '('", _offset_pos(text, i, loc))
            opened.pop()
    if opened:
        raise _Fail("'(' is never closed", _offset_pos(text, opened[-1], loc),
                    hint="unbalanced parentheses: add the missing ')'")


def _offset_pos(text: str, index: int, loc: _Locator) -> SourcePos:
    line = text.count("\n", 0, index) + 1
    col = index - (text.rfind("\n", 0, index) + 1) + 1
    return loc.at(line, col)


def _explain(e: UnexpectedInput, text: str, form: str, loc: _Locator) -> _Fail:
    line, col = (e.line if e.line > 0 else 1), (e.column if e.column > 0 else 1)
    pos = loc.at(line, col)
    if isinstance(e, UnexpectedCharacters):
        at = e.pos_in_stream or 0
        ch = text[at:at + 1]
        if ch in _FOREIGN and not (ch == "=" and text[at + 1:at + 2] == "="):
            return _Fail(_FOREIGN[ch], pos)
        sign = non_ascii_sign(text, at)  # 5 µm, 90°; s^−1 at the sign past the '^'
        if sign is not None:
            return _Fail(sign.message, loc.at(line, col + sign.offset - at), sign.hint)
        return _Fail(f"unexpected character {ch!r}; expected {_expected(set(e.allowed))}", pos)
    if isinstance(e, UnexpectedToken):
        if e.token.type.endswith("_KW_EQ"):  # '=' outside a keyword argument
            return _Fail(_FOREIGN["="], pos)
        if e.token.type.endswith("STRING"):
            return _Fail(f"unexpected text {e.token!s}: a text in double quotes only "
                         "names a model file, as in snap(model=\"models/snap.json\")", pos)
        if e.token.type == "$END":
            end = _offset_pos(text, len(text.rstrip()), loc)
            trailing = _TRAILING_OP.search(text)
            if trailing and trailing.group(1) == "->":
                return _Fail("the text ends after '->'; name the state to go to", end)
            if trailing:
                return _Fail(f"the text ends after '{trailing.group(1)}'; "
                             "something must follow it", end)
            if "_ARROW" in e.expected:
                return _Fail(f"'->' is missing: this must be {_FORM[form]}", end)
            return _Fail(f"the text ends early; expected {_expected(set(e.expected))}", end)
        if form != "expression" and "_ARROW" in e.expected and e.token.type == "NAME":
            return _Fail(f"unexpected {str(e.token)!r}; this must be {_FORM[form]}", pos)
        return _Fail(f"unexpected {str(e.token)!r}; expected {_expected(set(e.expected))}", pos)
    return _Fail(f"cannot read {_FORM[form]}", pos)  # pragma: no cover - lark has no others


_LAST_WORD = re.compile(r"^(?P<head>.*\S)\s+(?P<name>[A-Za-z_]\w*)\s*$", re.S)


def _missing_arrow(text: str, form: str, loc: _Locator) -> _Fail | None:
    """``Fz > 3 N done`` / ``2 s failed``: the target is there, only ``->`` is missing."""
    if form == "expression" or "->" in text:
        return None
    m = _LAST_WORD.match(text)
    if m is None:
        return None
    try:
        _parser().parse(text, start="expression")
        return None  # a whole condition (or time) alone: the target is missing too
    except UnexpectedInput:
        pass
    try:
        _parser().parse(f"{m.group('head')} -> {m.group('name')}", start=form)
    except UnexpectedInput:
        return None
    return _Fail(f"'->' is missing before '{m.group('name')}': this must be {_FORM[form]}",
                 _offset_pos(text, m.start("name"), loc))


# Parse-tree rules that are no node of the expression tree (the start rules).
_WRAPPERS = frozenset({"expression", "transition", "timeout"})
# Rules folded into a left-deep chain of BinOp nodes: k operands make k - 1 levels.
_CHAINS = frozenset({"sum", "product"})


def _where(item: Tree[Token] | Token, loc: _Locator) -> SourcePos:
    if isinstance(item, Token):
        return loc.tok(item)
    return loc.meta(item.meta)


def _check_depth(tree: Tree[Token], loc: _Locator) -> None:
    """Refuse an expression whose tree would be deeper than MAX_EXPRESSION_DEPTH.

    Lark's LALR parser builds the parse tree without recursion; the transformer below, the
    signal typing, the solver and the runtime then walk the expression tree recursively.
    This walk is iterative and measures the depth those walks will meet, so a condition of
    5,000 nested 'not's is a positioned error rather than a RecursionError.
    """
    todo: list[tuple[Tree[Token] | Token, int]] = [(tree, 1)]
    while todo:
        item, level = todo.pop()
        if level > MAX_EXPRESSION_DEPTH:
            raise _Fail(f"the expression nests deeper than {MAX_EXPRESSION_DEPTH} levels here, "
                        "the limit (MAX_EXPRESSION_DEPTH): each 'not', unary '-', function "
                        "call, comparison and operator is a level", _where(item, loc),
                        hint="split the condition, or name a part of it as an output")
        if not isinstance(item, Tree):
            continue
        kids = [c for c in item.children if isinstance(c, Tree)]
        rule = str(item.data).removeprefix("expressions__")  # as the .task grammar has it
        if rule in _WRAPPERS:
            todo.extend((c, level) for c in kids)
        elif rule in _CHAINS:
            k = len(kids)
            # Operand i of the chain (a + b + c = (a + b) + c) sits k - max(i, 1) below it.
            todo.extend((c, level + k - max(i, 1)) for i, c in enumerate(kids))
        else:
            todo.extend((c, level + 1) for c in kids)


def _parse(text: str, form: str, start: SourcePos | None) -> Any:
    loc = _Locator(start)
    try:
        if text.strip() == "":
            raise _Fail(f"empty text; expected {_FORM[form]}", loc.at(1, 1))
        _check_parens(text, loc)
        try:
            tree = _parser().parse(text, start=form)
        except UnexpectedInput as e:
            raise _missing_arrow(text, form, loc) or _explain(e, text, form, loc) from e
        return _transform(_ToAst(loc), tree, loc)
    except _Fail as f:
        raise TaskFileError([Diagnostic(f.message, f.pos, hint=f.hint)]) from f


def _transform(transformer: _ToAst, tree: Tree[Token], loc: _Locator) -> Any:
    """Check the depth, then transform; a refusal inside the transformer is its _Fail."""
    _check_depth(tree, loc)
    try:
        return transformer.transform(tree)
    except VisitError as e:
        if isinstance(e.orig_exc, _Fail):
            raise e.orig_exc from e
        raise


class _FromTaskTree(_ToAst):
    """The same transformer for the expression rules as the .task grammar imports them."""


for _rule in ("expression", "or_expr", "and_expr", "not_", "comparison", "sum", "product",
              "neg", "name", "call", "quantity", "keyword"):
    setattr(_FromTaskTree, f"expressions__{_rule}", getattr(_ToAst, _rule))


def expression_from_tree(tree: Tree[Token], filename: str) -> Expr:
    """The expression of a subtree of a whole-file ``.task`` parse (its positions are the
    file's already): the text is not parsed a second time."""
    loc = _Locator(SourcePos(filename, 1, 1))
    try:
        result: Expr = _transform(_FromTaskTree(loc), tree, loc)
    except _Fail as f:
        raise TaskFileError([Diagnostic(f.message, f.pos, hint=f.hint)]) from f
    return result


def parse_expression(text: str, start: SourcePos | None = None) -> Expr:
    """Parse an expression or condition (``"abs(error(z)) < 0.5 mm"``, ``"phi + theta"``)."""
    result: Expr = _parse(text, "expression", start)
    return result


def parse_transition(text: str, start: SourcePos | None = None) -> tuple[Expr, Target]:
    """Parse ``"COND -> STATE"`` into the condition and the target state."""
    result: tuple[Expr, Target] = _parse(text, "transition", start)
    return result


def parse_timeout(text: str, start: SourcePos | None = None) -> tuple[Expr, Target]:
    """Parse ``"3 s -> failed"`` into the time (a Num, or an expression of parameters such
    as ``push_time + 1 s``; dims checked by the caller) and target."""
    result: tuple[Expr, Target] = _parse(text, "timeout", start)
    return result
