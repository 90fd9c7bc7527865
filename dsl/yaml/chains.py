"""The ``frames`` and ``chains`` sections of a YAML task file -> ``dsl.chains`` nodes.

A frame is ``{scene: NAME}`` or ``{robot: NAME}``; a chain gives its frames ``o1``, ``f1``,
``f2``, ``o2`` and its links ``o1_f1``, ``f1_f2``, ``f2_o2``, each a list of transforms
(``{translate: {x: x, z: -z_u}}``, ``{rotate_zyx: [phi, theta, psi], uncertain: true}``,
``{fixed: {xyz: [...], rpy: [...]}}``). A node's ``pos`` is where its YAML value starts.
"""

from __future__ import annotations

from typing import Any

from yaml.nodes import Node

from dsl.chains import AxisCoord, Chain, Fixed, FrameSpec, RotateZYX, Translate
from dsl.fields import q_of
from dsl.yaml.reader import Key, Reader, Skip, join
from dsl.yaml.values import names_value, one_key, text_value


def read_frame(r: Reader, node: Node, path: str, name: str) -> FrameSpec:
    """``{scene: box_slot}`` or ``{robot: flange}``: where an object frame's pose comes from."""
    source, vnode = one_key(r, node, path, ["scene", "robot"], f"frame '{name}'")
    return r.build(FrameSpec, {"source": source, "ref": r.text(vnode, join(path, source))},
                   node, path)


def _translate(r: Reader, node: Node, path: str) -> tuple[AxisCoord, ...]:
    axes = []
    for axis, vnode, sub in r.items(node, path, "translate"):
        if axis not in ("x", "y", "z"):
            r.unknown_key(vnode, axis, sub, ["x", "y", "z"], "translate")
            raise Skip(path)
        coord = r.text(vnode, sub, "a translated axis")
        sign = -1 if coord.startswith("-") else 1
        axes.append(r.build(AxisCoord, {"axis": axis, "coord": coord.lstrip("-").strip(),
                                        "sign": sign}, vnode, sub))
    return tuple(axes)


def _rotate(r: Reader, node: Node, path: str) -> tuple[str, ...]:
    names = names_value(r, node, path)
    if len(names) != 3:
        raise r.fail(node, f"rotate_zyx takes three angle names [phi, theta, psi], got "
                     f"{len(names)}", path)
    return names


def _fixed(r: Reader, node: Node, path: str) -> dict[str, Any]:
    fields: dict[str, Any] = {}
    parts = {q_of(Fixed, f).key: f for f in ("xyz_m", "rpy_rad")}
    for key, vnode, sub in r.items(node, path, "fixed"):
        if key not in parts:
            r.unknown_key(vnode, key, sub, list(parts), "fixed")
            raise Skip(path)
        field = parts[key]
        values = [r.field_value(item, isub, q_of(Fixed, field)).value_si
                  for _, item, isub in r.elements(vnode, sub, key)]
        if len(values) != 3:
            raise r.fail(vnode, f"{key} takes three values, got {len(values)}", sub)
        fields[field] = tuple(values)
    return fields


_TRANSFORMS = ["translate", "rotate_zyx", "fixed"]


def _transform(r: Reader, node: Node, path: str) -> Any:
    kinds: list[tuple[str, Node, str]] = []
    uncertain = False
    failed = False
    for key, vnode, sub in r.items(node, path, "a chain link"):
        if key in _TRANSFORMS:
            kinds.append((key, vnode, sub))
        elif key == "uncertain":
            uncertain = r.boolean(vnode, sub, "uncertain")
        else:
            r.unknown_key(vnode, key, sub, [*_TRANSFORMS, "uncertain"], "a chain link")
            failed = True
    if len(kinds) != 1:
        raise r.fail(node, "each chain link gives one transform: translate, rotate_zyx or fixed"
                     + (f"; got {', '.join(k for k, _, _ in kinds)}" if kinds else ""), path)
    if failed:
        raise Skip(path)
    kind, vnode, sub = kinds[0]
    if kind == "translate":
        return r.build(Translate, {"axes": _translate(r, vnode, sub), "uncertain": uncertain},
                       node, path)
    if kind == "rotate_zyx":
        return r.build(RotateZYX, {"coords": _rotate(r, vnode, sub), "uncertain": uncertain},
                       node, path)
    if uncertain:
        raise r.fail(node, "a fixed transform has no coordinates; 'uncertain' applies to "
                     "translate and rotate_zyx", join(path, "uncertain"))
    return r.build(Fixed, _fixed(r, vnode, sub), node, path)


def _link(r: Reader, node: Node, path: str) -> tuple[Any, ...]:
    return r.each(node, path, "a chain link", _transform)


# The keys of a chain (dsl.yaml.writer writes them back).
CHAIN_KEYS = {
    "o1": Key("o1", text_value),
    "f1": Key("f1", text_value),
    "f2": Key("f2", text_value),
    "o2": Key("o2", text_value),
    "o1_f1": Key("o1_f1", _link),
    "f1_f2": Key("f1_f2", _link),
    "f2_o2": Key("f2_o2", _link),
}


def read_chain(r: Reader, node: Node, path: str, name: str) -> Chain:
    """A chain's frames and its three links, each a list of transforms."""
    return r.section(node, path, f"chain '{name}'", Chain, CHAIN_KEYS)
