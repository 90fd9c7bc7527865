"""Reading a ``.task`` parse tree: positions, key paths, quantities, collected errors.

:mod:`dsl.text.front` and :mod:`dsl.text.states` hold what each statement means; this
module holds the machinery they run on. A :class:`Builder` records a diagnostic for every
problem and raises :class:`Skip` to abandon the one statement at fault, so independent
errors elsewhere in the file are still found (the same scheme as ``dsl.yaml.reader``).

Key paths are those of the YAML syntax (``states.approach.until[0]``), so that
``dsl.checks`` and the messages are shared by both syntaxes.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from typing import Any

from lark import Token, Tree
from pydantic import BaseModel, ValidationError

from dsl.collector import Collector, Skip
from dsl.errors import (
    Diagnostic,
    Problem,
    SourcePos,
    TaskFileError,
    field_word,
    validation_words,
)
from dsl.expression_parser import expression_from_tree, parse_expression
from dsl.expression_tree import Expr
from dsl.fields import Q, Sourced, keyed, required
from dsl.name_suggestions import did_you_mean
from dsl.params import ParamTable
from dsl.presets import preset_fillable, preset_problem
from dsl.source_map import SourceMap
from dsl.units import Quantity, UnitError, normalize_unit_text
from dsl.yaml.reader import field_problem, join

# The number of a quantity as written, with its sign (`- 3` is spelt `-3`).
_NUMBER = re.compile(r"\s*(-?\s*(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)")


@dataclass
class TaskSource:
    """What the front end learnt about the text besides the model.

    ``source`` maps key paths to positions (for diagnostics of ``dsl.checks``);
    ``quantities`` holds setpoints, gains and stiffnesses as written, checked against their
    output once the outputs are known; ``anchors`` is every statement as (line, column, key
    path) in file order, and ``spelled`` every quantity's text as written, by key path: the
    formatter keeps comments next to their statement and quantities as the author wrote them.
    """

    source: SourceMap = field(default_factory=SourceMap)
    quantities: dict[str, tuple[Quantity, SourcePos]] = field(default_factory=dict)
    anchors: list[tuple[int, int, str]] = field(default_factory=list)
    spelled: dict[str, str] = field(default_factory=dict)


Item = Tree[Token] | Token


class Builder(Collector):
    """Turns one file's parse tree into model objects, collecting every diagnostic."""

    def __init__(self, text: str, filename: str, table: ParamTable | None = None) -> None:
        self.text = text
        self.file = filename
        # The parameters declared so far (``param`` lines come before their use).
        self.table = table or ParamTable()
        self.diags: list[Diagnostic] = []
        self.out = TaskSource()

    # --- positions and errors ---------------------------------------------------------

    def pos(self, item: Item) -> SourcePos:
        if isinstance(item, Token):
            return SourcePos(self.file, item.line or 1, item.column or 1)
        return SourcePos(self.file, getattr(item.meta, "line", 1), getattr(item.meta, "column", 1))

    def fail(self, where: Item | SourcePos, message: str | Problem, path: str = "",
             hint: str = "") -> Skip:
        return self.record(where if isinstance(where, SourcePos) else self.pos(where),
                           message, path, hint)

    def mark(self, path: str, item: Item, anchor: bool = True) -> SourcePos:
        """Record where ``path`` is written; ``anchor``: a statement the formatter keeps."""
        pos = self.pos(item)
        self.out.source.values.setdefault(path, pos)
        if anchor:
            self.out.anchors.append((pos.line, pos.col, path))
        return pos

    def mark_value(self, path: str, item: Item) -> None:
        """Record that the value of ``path`` is the name at ``item`` (``ft_sensr`` of
        ``ft_sensor ft_sensr``): a problem found with it after the load (a site the robot
        model lacks) is shown at the name, as YAML shows it at its value, not its key."""
        self.out.source.values[path] = self.pos(item)

    def mark_key(self, path: str, item: Item) -> None:
        """Record that ``path``'s key is the name at ``item`` (a tree branch's label, a
        belief's state): a problem with the name found after the load (a label the
        observation model lacks) is shown at it, as YAML shows it at its key."""
        self.out.source.keys[path] = self.pos(item)

    def choice(self, tok: Token, choices: list[str], what: str, path: str) -> str:
        """``tok`` must be one of ``choices``; else an error with a suggestion."""
        word = str(tok)
        if word in choices:
            return word
        raise self.fail(tok, f"unknown {what} '{word}'{did_you_mean(word, choices)}; {what}s are "
                        f"{', '.join(choices)}", path)

    def once(self, seen: dict[str, Item], key: str, item: Item, what: str, path: str) -> None:
        """Report a statement given a second time (the first one is kept)."""
        if key in seen:
            first = self.pos(seen[key])
            raise self.fail(item, f"{what} is given twice (first at line {first.line})", path)
        seen[key] = item

    # --- values -------------------------------------------------------------------------

    def text_of(self, item: Item) -> str:
        """A NAME as written, or the content of a STRING."""
        assert isinstance(item, Token)
        if item.type != "STRING":
            return str(item)
        try:
            value = json.loads(str(item))
        except json.JSONDecodeError as e:
            at = self.pos(item)
            raise self.fail(SourcePos(at.file, at.line, at.col + e.pos),
                            f"invalid text: {e.msg.lower()}",
                            hint='inside "...", write \\" for a quote and \\\\ for a '
                                 'backslash') from e
        assert isinstance(value, str)
        return value

    def quantity(self, tree: Item, path: str) -> Quantity:
        """A quantity with any dimension, as written (``-3 mm``, ``8 /s``, ``2``)."""
        assert isinstance(tree, Tree)
        start, end = tree.meta.start_pos, tree.meta.end_pos
        written = self.text[start:end]
        try:
            q = self.table.value(written, self.pos(tree), path)
        except UnitError as e:
            at = self.pos(tree)
            raise self.fail(SourcePos(at.file, at.line, at.col + e.offset), e.message, path,
                            e.hint) from e
        except TaskFileError as e:
            raise self.absorb(e, path) from e
        if isinstance(q.value_si, Sourced):
            self.out.spelled[path] = q.value_si.source
            return q
        number = _NUMBER.match(written)
        assert number is not None  # the grammar read a number here
        spelled = number.group(1).replace(" ", "").replace("\t", "")
        self.out.spelled[path] = f"{spelled} {normalize_unit_text(q.unit_text)}".rstrip()
        return q

    def field_value(self, tree: Item, path: str, field: Q) -> float:
        """A quantity of a model field: its dimension (unless the output's) and its range;
        the SI value."""
        q = self.quantity(tree, path)
        assert isinstance(tree, Tree)
        why = field_problem(field, q, self.text[tree.meta.start_pos:tree.meta.end_pos])
        if why is not None:
            raise self.fail(tree, why, path)
        return q.value_si

    def keep(self, tree: Item, path: str, field: Q) -> float:
        """A quantity whose dimension depends on its output: kept for ``dsl.checks``."""
        value = self.field_value(tree, path, field)
        self.out.quantities[path] = (self.quantity(tree, path), self.pos(tree))
        return value

    def setpoint(self, tree: Item, path: str, field: Q) -> tuple[float, Expr | None]:
        """A setpoint: a quantity (as :meth:`keep`: ``(value, None)``), or an expression
        that reads signals, evaluated every tick (``(0.0, expr)``; typed by dsl.checks)."""
        assert isinstance(tree, Tree)
        written = self.text[tree.meta.start_pos:tree.meta.end_pos]
        try:
            found = self.table.setpoint(written, self.pos(tree), path)
        except UnitError:
            return self.keep(tree, path, field), None  # reports it as a quantity would
        except TaskFileError as e:
            raise self.absorb(e, path) from e
        if isinstance(found, Quantity):
            if not isinstance(found.value_si, Sourced):
                return self.keep(tree, path, field), None
            # A constant expression (``3 mm + 0.5 mm``): as keep(), from the folded value.
            why = field_problem(field, found, written)
            if why is not None:
                raise self.fail(tree, why, path)
            self.out.spelled[path] = found.value_si.source
            self.out.quantities[path] = (found, self.pos(tree))
            return found.value_si, None
        self.out.spelled[path] = found.to_text()
        return 0.0, found

    def expr(self, tree: Item, path: str) -> Expr:
        """An expression, read by the expression front end from its text (one grammar)."""
        try:
            if isinstance(tree, Tree):
                parsed = expression_from_tree(tree, self.file)
            else:
                start, end = tree.start_pos or 0, tree.end_pos or 0
                parsed = parse_expression(self.text[start:end], self.pos(tree))
            return self.table.condition(parsed, path)
        except TaskFileError as e:
            raise self.absorb(e, path) from e

    def build(self, model: type[BaseModel], fields: dict[str, Any], where: Item | SourcePos,
              path: str, names: dict[str, str] | None = None) -> Any:
        """``model(**fields)`` with its position; a ValidationError becomes diagnostics.

        ``names`` maps model fields to the words of the file, for the key path.
        """
        pos = where if isinstance(where, SourcePos) else self.pos(where)
        try:
            return model(pos=pos, **fields)
        except ValidationError as e:
            for err in e.errors():
                loc = [str(p) for p in err["loc"]]
                head = (names or {}).get(loc[0], field_word(loc[0])) if loc else ""
                sub = join(path, head) if head else path
                msg = validation_words(err)
                at = self.out.source.values.get(sub, pos)
                self.fail(at, f"{sub.rsplit('.', 1)[-1]}: {msg[:1].lower()}{msg[1:]}", sub)
            raise Skip(path) from e


def tokens(tree: Tree[Token]) -> list[Token]:
    """The tokens among a tree's children (placeholders dropped)."""
    return [c for c in tree.children if isinstance(c, Token)]


def subtrees(tree: Tree[Token], name: str | None = None) -> list[Tree[Token]]:
    """The subtrees among a tree's children, optionally only those of rule ``name``."""
    return [c for c in tree.children if isinstance(c, Tree) and (name is None or c.data == name)]


def keyed_line(b: Builder, tree: Tree[Token], rule: str, model: type[BaseModel],
               section: str, where: str) -> Any:
    """A line of ``word quantity, ...`` items into ``model``: the words are the keys of its
    quantity fields (``dsl.fields``), the grammar lists them (``!limit: ("force" | ...)``)."""
    table = keyed(model)
    fields: dict[str, Any] = {}
    seen: dict[str, Any] = {}
    failed = False
    for item in subtrees(tree, "preset"):  # a named preset (dsl.presets): the sensor line's
        try:
            b.once(seen, "preset", item, "'preset'", f"{section}.preset")
            b.mark(f"{section}.preset", item.children[0], anchor=False)
            fields["preset"] = b.text_of(item.children[0])
            why = preset_problem(model.__name__, fields["preset"])
            if why is not None:
                raise b.fail(item.children[0], why, f"{section}.preset")
        except Skip:
            failed = True
    supplied = preset_fillable(model.__name__, fields)
    for item in subtrees(tree, rule):
        word = str(item.children[0])
        field, q = table[word]
        path = f"{section}.{word}"
        try:
            b.once(seen, word, item, f"'{word}'", path)
            b.mark(path, item.children[1], anchor=False)
            fields[field] = b.field_value(item.children[1], path, q)
        except Skip:
            failed = True
    require(b, seen, [k for k, (f, _) in table.items()
                      if required(model, f) and f not in supplied], tree, section, where)
    if failed:
        raise Skip(section)
    return b.build(model, fields, tree, section, {f: k for k, (f, _) in table.items()})


def require(b: Builder, seen: dict[str, Any], words: list[str], tree: Item, path: str,
            where: str) -> None:
    """Report each of ``words`` not ``seen`` in ``where`` (a block or line), then Skip."""
    missing = [w for w in words if w not in seen]
    for w in missing:
        b.fail(tree, f"missing '{w}' in {where}", f"{path}.{w}" if path else w)
    if missing:
        raise Skip(path)
