"""The ``tree`` block of ``.task`` files (``dsl.trees``), read and written.

::

    tree observations "models/peg_observation.json":
        belief S5 0.5, S6 0.5
        Downward:
            in_hole -> success
            touch_left -> Right:
                in_hole -> success
                other -> failure

A decision node is ``ELEMENT:`` with one branch per line, ``LABEL -> success|failure``
(a leaf) or ``LABEL -> ELEMENT:`` and its own indented branches. Key paths are the YAML
ones (``tree.root``, ``tree.root.branches.touch_left``).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from lark import Token, Tree

from dsl.text.reader import Builder, Skip, subtrees
from dsl.trees import TaskTree, TreeNode

_RESULTS = ["success", "failure"]


def _node(b: Builder, tree: Tree[Token], path: str) -> TreeNode:
    element = tree.children[0]
    assert isinstance(element, Token)
    b.mark(path, tree)
    branches: dict[str, TreeNode] = {}
    failed = False
    for br in subtrees(tree, "tree_branch"):
        label_tok, target = br.children
        assert isinstance(label_tok, Token)
        label = b.text_of(label_tok)
        sub = f"{path}.branches.{label}"
        b.mark_key(sub, label_tok)
        try:
            if label in branches:
                raise b.fail(label_tok, f"branch '{label}' is given twice in the node of "
                             f"'{element}'", sub)
            if isinstance(target, Tree):
                branches[label] = _node(b, target, sub)
            else:
                assert isinstance(target, Token)
                b.mark(sub, br)
                result = b.choice(target, _RESULTS, "tree result", sub)
                branches[label] = b.build(TreeNode, {"result": result}, target, sub)
        except Skip:
            failed = True
    if failed:
        raise Skip(path)
    node: TreeNode = b.build(TreeNode, {"element": str(element), "branches": branches}, tree,
                             path)
    return node


def read_tree(b: Builder, tree: Tree[Token]) -> TaskTree:
    """The ``tree [observations PATH]:`` block."""
    fields: dict[str, Any] = {}
    if tree.children[0] is not None:
        fields["observations"] = b.text_of(tree.children[0])
    roots = subtrees(tree, "tree_node")
    if len(roots) != 1:
        where = roots[1] if roots else tree
        raise b.fail(where, f"a tree has one root node, got {len(roots)}", "tree.root")
    belief: dict[str, float] = {}
    for line in subtrees(tree, "belief"):
        for item in subtrees(line, "belief_item"):
            state, prob = item.children
            if str(state) in belief:
                raise b.fail(state, f"belief of '{state}' is given twice", "tree.initial_belief")
            b.mark_key(f"tree.initial_belief.{state}", state)
            belief[str(state)] = float(str(prob))
    if belief:
        b.mark("tree.initial_belief", subtrees(tree, "belief")[0], anchor=False)
        fields["initial_belief"] = belief
    fields["root"] = _node(b, roots[0], "tree.root")
    out: TaskTree = b.build(TaskTree, fields, tree, "tree", {"initial_belief": "belief"})
    return out


def tree_lines(tree: TaskTree | None, add: Callable[..., None],
               text: Callable[[str], str]) -> None:
    """Write the tree block; ``text`` spells a name or a quoted string."""
    if tree is None:
        return
    head = "tree" + (f" observations {text(tree.observations)}" if tree.observations else "")
    add(head + ":", 0, ("tree",), True)
    if tree.initial_belief:
        add("belief " + ", ".join(f"{k} {v:.12g}" for k, v in tree.initial_belief.items()), 1)

    def node(n: TreeNode, depth: int, path: str, prefix: str) -> None:
        add(f"{prefix}{n.element}:", depth, (path,))
        for label, child in n.branches.items():
            sub = f"{path}.branches.{label}"
            if child.result is not None:
                add(f"{text(label)} -> {child.result}", depth + 1, (sub,))
            else:
                node(child, depth + 1, sub, f"{text(label)} -> ")

    node(tree.root, 1, "tree.root", "")


__all__ = ["read_tree", "tree_lines"]
