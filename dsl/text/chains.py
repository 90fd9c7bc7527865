"""The ``frame`` lines and ``chain`` blocks of a ``.task`` file -> ``dsl.chains`` nodes.

Key paths are the YAML front end's (``chains.NAME.o1_f1[0]``); a node's ``pos`` is where
its statement (or, for a link's transform, its keyword) starts.
"""

from __future__ import annotations

from typing import Any

from lark import Token, Tree

from dsl.chains import AxisCoord, Chain, Fixed, FrameSpec, RotateZYX, Translate
from dsl.fields import q_of
from dsl.text.reader import Builder, Skip, subtrees, tokens


def read_frame(b: Builder, tree: Tree[Token], path: str) -> FrameSpec:
    """``frame NAME scene|robot REF``: where an object frame's pose comes from."""
    _, source, ref = tree.children
    assert isinstance(source, Token)
    kind = b.choice(source, ["scene", "robot"], "frame source", path)
    b.mark_value(f"{path}.{kind}", ref)
    return b.build(FrameSpec, {"source": kind, "ref": b.text_of(ref)}, tree, path)


def _translate(b: Builder, tree: Tree[Token], path: str) -> Translate:
    axes = []
    for i, ax in enumerate(subtrees(tree, "axis")):
        axis_tok, minus, coord = ax.children
        assert isinstance(axis_tok, Token)
        axis = b.choice(axis_tok, ["x", "y", "z"], "axis", f"{path}.axes[{i}]")
        name = str(coord) if coord is not None else axis
        axes.append(b.build(AxisCoord, {"axis": axis, "coord": name,
                                        "sign": -1 if minus is not None else 1}, ax, path))
    return b.build(Translate, {"axes": tuple(axes), "uncertain": tree.children[0] is not None},
                   tree, path)


def _fixed(b: Builder, tree: Tree[Token], path: str) -> Fixed:
    if tree.children[0] is not None:
        raise b.fail(tree, "a fixed transform has no coordinates; 'uncertain' applies to "
                     "translate and rotate_zyx", path)
    fields: dict[str, Any] = {}
    for vec in subtrees(tree, "vector"):
        name_tok, *qtrees = vec.children
        assert isinstance(name_tok, Token)
        parts = {q_of(Fixed, f).key: f for f in ("xyz_m", "rpy_rad")}
        name = b.choice(name_tok, list(parts), "fixed part", path)
        field = parts[name]
        if field in fields:
            raise b.fail(vec, f"{name} is given twice in one fixed transform", path)
        if len(qtrees) != 3:
            raise b.fail(vec, f"{name} takes three values, got {len(qtrees)}", path)
        fields[field] = tuple(b.field_value(q, f"{path}.{name}[{i}]", q_of(Fixed, field))
                              for i, q in enumerate(qtrees))
    return b.build(Fixed, fields, tree, path)


def _transform(b: Builder, tree: Tree[Token], path: str) -> Any:
    if tree.data == "translate":
        return _translate(b, tree, path)
    if tree.data == "rotate":
        coords = tuple(str(t) for t in tokens(tree) if t.type == "NAME")
        return b.build(RotateZYX, {"coords": coords, "uncertain": tree.children[0] is not None},
                       tree, path)
    return _fixed(b, tree, path)


_LINKS = ["o1_f1", "f1_f2", "f2_o2"]


def read_chain(b: Builder, tree: Tree[Token], path: str) -> Chain:
    """A ``chain`` block: its frames ``o1 -> f1 -> f2 -> o2`` and its three links."""
    _, o1, f1, f2, o2, *links = tree.children
    fields: dict[str, Any] = {}
    for key, tok in zip(("o1", "f1", "f2", "o2"), (o1, f1, f2, o2), strict=True):
        b.mark(f"{path}.{key}", tok, anchor=False)
        fields[key] = str(tok)
    seen: dict[str, Any] = {}
    failed = False
    for link in links:
        assert isinstance(link, Tree)
        name_tok = link.children[0]
        assert isinstance(name_tok, Token)
        try:
            name = b.choice(name_tok, _LINKS, "link", f"{path}.{name_tok}")
            sub = f"{path}.{name}"
            b.once(seen, name, link, f"link {name}", sub)
            b.mark(sub, link)
            out = []
            for i, t in enumerate(subtrees(link)):
                b.mark(f"{sub}[{i}]", t, anchor=False)
                try:
                    out.append(_transform(b, t, f"{sub}[{i}]"))
                except Skip:
                    failed = True
            fields[name] = tuple(out)
        except Skip:
            failed = True
    missing = [k for k in _LINKS if k not in seen]
    if missing and not failed:
        b.fail(tree, f"missing link {', '.join(missing)} in chain '{tree.children[0]}': a chain "
               "gives o1_f1, f1_f2 and f2_o2", f"{path}.{missing[0]}")
    if failed or missing:
        raise Skip(path)
    return b.build(Chain, fields, tree, path)
