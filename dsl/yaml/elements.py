"""The YAML ``elements`` and ``tree`` sections and a state's ``run`` (``dsl.elements``,
``dsl.trees``).

::

    elements:
      Downward:
        description: 5 mm down, y and theta compliant
        constraints:
          z: {force: 12 N, gain: 1 mm/s/N}
          x: hold
        free: [psi]                  # left without a constraint on purpose
        step: {z: -5 mm}             # the step size: a travel along one output
        stop: ["Fz > 10 N", "abs(Mtheta) > 1 N m"]   # the stop thresholds
    states:
      downward:
        run: Downward -> rest        # or {element: Downward, goto: rest}
        timeout: 3 s -> failed
    tree:
      observations: models/peg_observation.json
      initial_belief: {S5: 0.5, S6: 0.5}
      root: {element: Downward, branches: {in_hole: {result: success}, ...}}

The key tables are read here and written by ``dsl.yaml.writer`` (through its
``SECTIONS``); the tree's nodes are the designer's JSON shape.
"""

from __future__ import annotations

from typing import Any

from yaml.nodes import MappingNode, Node

from dsl import model as m
from dsl.elements import Element, ElementStep
from dsl.trees import MAX_TREE_DEPTH, TaskTree, TreeNode
from dsl.yaml.reader import Key, Reader, Skip
from dsl.yaml.states import _constraints, _fail_if, _free, _keep
from dsl.yaml.values import text_value


def _step(r: Reader, node: Node, path: str) -> ElementStep:
    pairs = list(r.items(node, path, "step"))
    if len(pairs) != 1:
        raise r.fail(node, "step must have exactly one key: the output it travels along, "
                     "e.g. 'step: {z: -5 mm}'", path)
    out, vnode, _ = pairs[0]
    value = _keep(ElementStep, "distance_si")(r, vnode, path)
    return r.build(ElementStep, {"output": out, "distance_si": value}, node, path)


ELEMENT_KEYS = {
    "description": Key("description", text_value, required=False),
    "constraints": Key("constraints", _constraints),
    "free": Key("free", lambda r, n, p: _free(r, n, p), required=False),
    "step": Key("step", _step),
    "stop": Key("stops", _fail_if, required=False),
}


def read_element(r: Reader, node: Node, path: str, name: str) -> Any:
    """One entry of ``elements``: ``NAME: {constraints: ..., free: [...], step: ...,
    stop: [...]}``."""
    return r.section(node, path, f"element '{name}'", Element, ELEMENT_KEYS)


def read_run(r: Reader, node: Node, path: str) -> m.ElementRun:
    """A state's ``run: ELEMENT -> TARGET`` (or ``{element: E, goto: T}``)."""
    if isinstance(node, MappingNode):
        keys = {"element": Key("element", text_value), "goto": Key("target", text_value)}
        run: m.ElementRun = r.section(node, path, "run", m.ElementRun, keys)
        return run
    text = r.text(node, path, "run")
    element, arrow, target = text.partition("->")
    if not arrow or not element.strip() or not target.strip():
        raise r.fail(node, f"run must be 'ELEMENT -> STATE', got '{text}'", path,
                     "e.g. 'run: Downward -> rest'")
    return r.build(m.ElementRun, {"element": element.strip(), "target": target.strip()},
                   node, path)


def _node(r: Reader, node: Node, path: str, depth: int = 0) -> TreeNode:
    if depth > MAX_TREE_DEPTH:
        raise r.fail(node, f"the tree is deeper than {MAX_TREE_DEPTH} elements", path)
    fields: dict[str, Any] = {}
    failed = False
    for key, vnode, sub in r.items(node, path, "a tree node"):
        try:
            if key in ("element", "result"):
                fields[key] = r.text(vnode, sub)
            elif key == "branches":
                branches = {}
                for label, bnode, bsub in r.items(vnode, sub, "branches"):
                    try:
                        branches[label] = _node(r, bnode, bsub, depth + 1)
                    except Skip:
                        failed = True
                fields["branches"] = branches
            else:
                r.unknown_key(vnode, key, sub, ["element", "branches", "result"], "a tree node")
                failed = True
        except Skip:
            failed = True
    if failed:
        raise Skip(path)
    return r.build(TreeNode, fields, node, path)


def _belief(r: Reader, node: Node, path: str) -> dict[str, float]:
    out = {}
    for state, vnode, sub in r.items(node, path, "initial_belief"):
        value = r.plain(vnode, sub)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise r.fail(vnode, f"the belief of '{state}' must be a number", sub)
        out[state] = float(value)
    return out


TREE_KEYS = {
    "observations": Key("observations", text_value, required=False),
    "initial_belief": Key("initial_belief", _belief, required=False),
    "root": Key("root", lambda r, n, p: _node(r, n, p)),
}


def read_tree(r: Reader, node: Node, path: str) -> Any:
    """The ``tree`` section."""
    return r.section(node, path, "the tree", TaskTree, TREE_KEYS)


def node_data(n: TreeNode) -> dict[str, Any]:
    """A tree node as the designer's JSON shape (the YAML writer's and ``explain``'s)."""
    if n.result is not None:
        return {"result": n.result}
    return {"element": n.element, "branches": {k: node_data(c) for k, c in n.branches.items()}}


__all__ = ["ELEMENT_KEYS", "TREE_KEYS", "node_data", "read_element", "read_run", "read_tree"]
