"""Readers of YAML values shared by the sections of :mod:`dsl.yaml.front`.

Each reader takes ``(reader, node, key_path)`` and returns a model value, or records a
diagnostic and raises :class:`~dsl.yaml.reader.Skip`.
"""

from __future__ import annotations

from typing import Any

from yaml.nodes import Node

from dsl.errors import TaskFileError
from dsl.expression_parser import parse_expression
from dsl.expression_tree import Expr
from dsl.fields import Q, keyed, required
from dsl.node import Node as ModelNode
from dsl.yaml.reader import Key, Reader, Skip


def quantity_value(field: Q) -> Any:
    """A reader of a quantity of the model field ``field``; gives its SI value."""
    def read(r: Reader, node: Node, path: str) -> float:
        return r.field_value(node, path, field).value_si
    return read


def quantity_keys(model: type[ModelNode]) -> dict[str, Key]:
    """The keys of ``model``'s quantity fields, derived from the fields (``dsl.fields``)."""
    return {key: Key(field, quantity_value(q), required(model, field))
            for key, (field, q) in keyed(model).items()}


def text_value(r: Reader, node: Node, path: str) -> str:
    return r.text(node, path)


def names_value(r: Reader, node: Node, path: str) -> tuple[str, ...]:
    what = path.rsplit(".", 1)[-1]
    return tuple(r.text(item, sub, f"each entry of {what}")
                 for _, item, sub in r.elements(node, path, what))


def section_value(model: type[ModelNode], keys: dict[str, Key], where: str) -> Any:
    def read(r: Reader, node: Node, path: str) -> Any:
        return r.section(node, path, where, model, keys)
    return read


def mapping_of(read_one: Any, what: str) -> Any:
    """A mapping name -> value, each value read by ``read_one(r, node, path, name)``."""
    def read(r: Reader, node: Node, path: str) -> dict[str, Any]:
        out: dict[str, Any] = {}
        failed = False
        for key, vnode, sub in r.items(node, path, what):
            try:
                out[key] = read_one(r, vnode, sub, key)
            except Skip:
                failed = True
        if failed:
            raise Skip(path)
        return out
    return read


def one_key(r: Reader, node: Node, path: str, choices: list[str], what: str) -> tuple[str, Node]:
    """A mapping with exactly one key from ``choices``: ``{uniform: [...]}``, ``{scene: x}``."""
    pairs = list(r.items(node, path, what))
    if len(pairs) != 1:
        raise r.fail(node, f"{what} must have exactly one key: one of {', '.join(choices)}", path)
    key, vnode, sub = pairs[0]
    if key not in choices:
        r.unknown_key(vnode, key, sub, choices, what)
        raise Skip(path)
    return key, vnode


def expr_value(r: Reader, node: Node, path: str, what: str) -> Expr:
    text = r.text(node, path, what)
    try:
        return r.table.condition(parse_expression(text, r.pos(node)), path)
    except TaskFileError as e:
        raise r.absorb(e, path) from e
