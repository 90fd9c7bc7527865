"""Reading composed YAML nodes: positions, key paths, typed scalars, collected errors.

:mod:`dsl.yaml.front` holds the table of sections; this module holds the machinery it
runs on. A :class:`Reader` records a diagnostic for every problem and raises
:class:`Skip` to abandon the one value at fault, so that independent errors elsewhere in
the file are still found.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from dsl.collector import Collector, Skip
from dsl.errors import (
    Diagnostic,
    Problem,
    SourcePos,
    TaskFileError,
    WrongDims,
    field_word,
    validation_words,
)
from dsl.fields import Q, renamed_key
from dsl.name_suggestions import closest
from dsl.params import ParamTable
from dsl.presets import preset_fillable
from dsl.source_map import SourceMap
from dsl.unit_reading import regrouped
from dsl.units import DIMENSIONLESS, Dims, Quantity, UnitError, dims_noun, dims_unit, dims_words

T = TypeVar("T")

_STR = "tag:yaml.org,2002:str"
_BOOL = "tag:yaml.org,2002:bool"
_NULL = "tag:yaml.org,2002:null"


def join(path: str, key: str | int) -> str:
    """``join("states", "a") == "states.a"``; ``join("until", 0) == "until[0]"``."""
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else key


_GLUED_COLON = re.compile(r":(?=\S)")
"""A ':' with no space after it, inside a plain key: no key of a task file has one."""


def is_null(node: Node) -> bool:
    """The key was given no value (``timeout:``)."""
    return isinstance(node, ScalarNode) and node.tag == _NULL


def kind_of(node: Node) -> str:
    """What a node is, in words, for "expected X, got Y" messages."""
    if isinstance(node, MappingNode):
        return "a mapping"
    if isinstance(node, SequenceNode):
        return "a list"
    if node.tag == _NULL:
        return "nothing"
    if node.tag == _BOOL:
        return f"true/false ({node.value})"
    if node.tag != _STR:
        return f"a number ({node.value})"
    return f"'{node.value}'"


@dataclass(frozen=True)
class Key:
    """One key of a YAML mapping: the model field it fills and how its value is read."""

    field: str
    read: Callable[[Reader, Node, str], Any]
    required: bool = True


class Reader(Collector):
    """Reads one file's composed YAML into model objects, collecting every diagnostic."""

    def __init__(self, filename: str, table: ParamTable | None = None) -> None:
        self.file = filename
        # The task's parameters (read before every other section), folded into quantities.
        self.table = table or ParamTable()
        self.param_section: dict[str, Any] | None = {}
        self.diags: list[Diagnostic] = []
        self.source = SourceMap()
        # Quantities whose dimension depends on the output they act on, by key path; they
        # are checked once the outputs are known (see dsl.checks.setpoint_units).
        self.quantities: dict[str, tuple[Quantity, SourcePos]] = {}
        self._construct = yaml.SafeLoader("")

    # --- positions and errors ---------------------------------------------------------

    def pos(self, node: Node) -> SourcePos:
        mark = node.start_mark
        quoted = isinstance(node, ScalarNode) and node.style in ("'", '"')
        return SourcePos(self.file, mark.line + 1, mark.column + 1 + (1 if quoted else 0))

    def fail(self, where: Node | SourcePos | None, message: str | Problem, path: str,
             hint: str = "") -> Skip:
        return self.record(self.pos(where) if isinstance(where, Node) else where, message,
                           path, hint)

    def each(self, node: Node, path: str, what: str,
             read_one: Callable[[Reader, Node, str], T]) -> tuple[T, ...]:
        """Read every element of a list with ``read_one``; report all that fail, then Skip."""
        out: list[T] = []
        failed = False
        for _, item, sub in self.elements(node, path, what):
            try:
                out.append(read_one(self, item, sub))
            except Skip:
                failed = True
        if failed:
            raise Skip(path)
        return tuple(out)

    # --- containers ---------------------------------------------------------------------

    def items(self, node: Node, path: str, what: str) -> Iterator[tuple[str, Node, str]]:
        """(key, value, key path) of a mapping; duplicate and non-text keys are reported."""
        if not isinstance(node, MappingNode):
            raise self.fail(node, f"{what} must be a mapping, got {kind_of(node)}", path)
        seen: set[str] = set()
        for knode, vnode in node.value:
            if not isinstance(knode, ScalarNode):
                self.fail(knode, f"a key of {what} must be a name, got {kind_of(knode)}", path)
                continue
            key = str(knode.value)
            sub = join(path, key)
            # A plain key: style None from PyYAML, "" from libyaml (quoted keys are left)
            glued = _GLUED_COLON.search(key) if not knode.style else None
            if glued is not None:  # x:{position: 5 mm} is the key 'x:{position'
                at = glued.start() + 1
                self.fail(knode, f"'{key}' reads as one key: YAML needs a space after the "
                          f"':' of '{key[:at]}'", sub)
                continue
            if key in seen:
                self.fail(knode, f"duplicate key '{key}' in {what}", sub)
                continue
            seen.add(key)
            self.source.keys[sub] = self.pos(knode)
            self.source.values[sub] = self.pos(vnode)
            if isinstance(vnode, MappingNode | SequenceNode) and vnode.flow_style is not True:
                self.source.blocks.add(sub)
            yield key, vnode, sub

    def elements(self, node: Node, path: str, what: str) -> Iterator[tuple[int, Node, str]]:
        if not isinstance(node, SequenceNode):
            raise self.fail(node, f"{what} must be a list, got {kind_of(node)}", path)
        for i, item in enumerate(node.value):
            sub = join(path, i)
            self.source.values[sub] = self.pos(item)
            yield i, item, sub

    def unknown_key(self, node: Node, key: str, path: str, valid: list[str], where: str,
                    model: type[BaseModel] | None = None) -> str | None:
        """Report an unknown key; returns the valid key it is close to, if any.

        A key that ``model`` has renamed (``dsl.fields.Q.renamed``) names its new spelling.
        """
        new = renamed_key(model, key) if model is not None else None
        close = new or closest(key, valid)
        guess = f" (did you mean '{close}'?)" if close else ""
        if new:
            guess = f" (did you mean '{new}'? '{key}' is the old name)"
        self.fail(self.source.keys.get(path, self.pos(node)),
                  f"unknown key '{key}' in {where}{guess}; valid keys are {', '.join(valid)}",
                  path)
        return close

    def section(self, node: Node, path: str, where: str, model: type[BaseModel],
                keys: Mapping[str, Key], extra: Mapping[str, Any] | None = None,
                table_order: bool = False) -> Any:
        """Read a mapping by its key table and build ``model`` from it. ``table_order``:
        read its keys in the table's order, not the file's (a mapping has none): the task's
        sections, so that what a section reads (a parameter, an output's signals) is known
        wherever the file puts it."""
        fields: dict[str, Any] = dict(extra or {})
        failed = False
        present: set[str] = set()
        unread: set[str] = set()
        items = list(self.items(node, path, where))
        if table_order:
            rank = {k: i for i, k in enumerate(keys)}
            items.sort(key=lambda kv: rank.get(kv[0], len(rank)))  # stable: unknown keys last
        for key, vnode, sub in items:
            if key not in keys:
                # A misspelt key is one mistake: its "missing key" is not reported again.
                meant = self.unknown_key(vnode, key, sub, list(keys), where, model)
                present.update([meant] if meant else [])
                failed = True
                continue
            present.add(key)
            try:
                fields[keys[key].field] = keys[key].read(self, vnode, sub)
            except Skip:
                failed = True
                unread.add(keys[key].field)
        # A named preset (dsl.presets) gives fields: those are not missing. A preset name
        # that could not be read still names one (its own error says what is wrong).
        supplied = preset_fillable(model.__name__, {**{f: "" for f in unread}, **fields})
        missing = [k for k, spec in keys.items()
                   if spec.required and k not in present and spec.field not in supplied]
        for k in missing:
            self.fail(node, f"missing key '{k}' in {where}", join(path, k))
        if failed or missing:
            raise Skip(where)
        return self.build(model, fields, node, path, keys)

    def build(self, model: type[BaseModel], fields: dict[str, Any], node: Node, path: str,
              keys: Mapping[str, Key] | None = None) -> Any:
        """``model(**fields)`` with its position; a ValidationError becomes diagnostics."""
        try:
            return model(pos=self.pos(node), **fields)
        except ValidationError as e:
            to_key = {spec.field: k for k, spec in (keys or {}).items()}
            for err in e.errors():
                loc = list(err["loc"])
                head = to_key.get(str(loc[0]), field_word(str(loc[0]))) if loc else ""
                sub = path
                for part in [head, *loc[1:]] if loc else []:
                    sub = join(sub, part if isinstance(part, int) else str(part))
                msg = validation_words(err)
                name = sub.rsplit(".", 1)[-1] or "the value"
                self.fail(self.source.find(sub), f"{name}: {msg[:1].lower()}{msg[1:]}", sub)
            raise Skip(path) from e

    # --- scalars ------------------------------------------------------------------------

    def text(self, node: Node, path: str, what: str = "this key") -> str:
        if not isinstance(node, ScalarNode) or node.tag == _NULL:
            raise self.fail(node, f"{what} must be a name or text, got {kind_of(node)}", path)
        return str(node.value)

    def boolean(self, node: Node, path: str, what: str = "this key") -> bool:
        if not isinstance(node, ScalarNode) or node.tag != _BOOL:
            raise self.fail(node, f"{what} must be true or false, got {kind_of(node)}", path)
        return bool(self._construct.construct_object(node))

    def integer(self, node: Node, path: str, what: str = "this key") -> int:
        if not isinstance(node, ScalarNode) or node.tag != "tag:yaml.org,2002:int":
            raise self.fail(node, f"{what} must be a whole number, got {kind_of(node)}", path)
        return int(self._construct.construct_object(node))

    def plain(self, node: Node, path: str) -> Any:
        """A scalar as YAML reads it: int, float or text. A boolean is refused: no value
        read this way is one, and a YAML ``yes`` would pass a number's test as 1."""
        if not isinstance(node, ScalarNode) or node.tag == _NULL:
            raise self.fail(node, f"expected a number or a name, got {kind_of(node)}", path)
        if node.tag == _BOOL:
            raise self.fail(node, f"expected a number or a name, got {kind_of(node)}: YAML "
                            f"reads yes, no, on, off, true and false as booleans; quote "
                            f"the word to mean it as a name", path)
        return self._construct.construct_object(node)

    def quantity(self, node: Node, path: str,
                 expected: str = "expected a quantity such as '10 mm'") -> Quantity:
        """A quantity with any dimension: ``-3 mm``, ``8 /s``, a bare number, or an
        expression of parameters (``push_force + 5 N``, folded by ``dsl.params``).
        ``expected``: what a value would be, for a key given none (or a boolean)."""
        if not isinstance(node, ScalarNode) or node.tag in (_NULL, _BOOL):
            raise self.fail(node, f"{expected}, got {kind_of(node)}", path)
        try:
            return self.table.value(str(node.value), self.pos(node), path)
        except UnitError as e:
            at = self.pos(node)
            where = SourcePos(at.file, at.line, at.col + e.offset)
            raise self.fail(where, e.message, path, e.hint) from e
        except TaskFileError as e:
            raise self.absorb(e, path) from e

    def field_value(self, node: Node, path: str, field: Q) -> Quantity:
        """A quantity of a model field: its dimension (unless the output's) and its range."""
        q = self.quantity(node, path, f"{field.what} must be {field.example_words()}")
        why = field_problem(field, q, str(getattr(node, "value", "")))
        if why is not None:
            raise self.fail(node, why, path)
        return q


def field_problem(field: Q, q: Quantity, written: str) -> str | Problem | None:
    """Why ``q``, read from the text ``written``, is no value of ``field`` (dimension, then
    range). Both syntaxes and the builder report through this one function."""
    if field.dims is not None and q.dims != field.dims:
        return dims_problem(field.what, q, field.dims)
    return field.problem(q.value_si, " ".join(written.split()))


def dims_problem(what: str, q: Quantity, dims: Dims) -> str | Problem:
    """The message for a quantity with the wrong dimension (or no unit at all); with its
    :class:`~dsl.errors.WrongDims` when the unit was written and has another dimension."""
    if q.dims == DIMENSIONLESS and dims != DIMENSIONLESS:
        return (f"missing unit: {what} is {dims_noun(dims)}; give the number a unit, "
                f"e.g. {q.written:g} {dims_unit(dims)}")
    # "a torque gain must be a torque gain" says nothing: then the unit is the rule.
    want = f"in {dims_unit(dims)}" if what == dims_noun(dims) else dims_words(dims)
    regroup = regrouped(q.unit_text, dims)
    if regroup is not None:
        return (f"{what} must be {want}; '{q.unit_text}' reads left to right as {regroup[0]}, "
                f"{dims_words(q.dims)}: write {regroup[1]}")
    got = dims_words(q.dims)
    return Problem(f"{what} must be {want}, got {got} ('{q.unit_text}')",
                   WrongDims(q.unit_text, got))
