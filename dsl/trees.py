"""Contingent task sequence trees: the task model's ``tree`` section.

A tree (docs/elements.md, "Trees") is what the designer of the task sequence tree method
produces: a decision node runs a task element (``dsl.elements``); the observation that
follows classifies the element's sensed outcome (the cluster label of its features, from
an observation model) and takes the branch of that label; a leaf is ``success`` or
``failure``. As JSON (the shape the designer writes)::

    {"element": "Downward", "branches": {"in_hole": {"result": "success"},
                                         "touch_left": {"element": "Right", ...}}}

The tree is entered like a state: a transition whose target is ``tree`` (the name is
reserved while a tree is declared). ``initial_belief`` is the belief over contact states
the tree was designed for (state -> probability, summing to 1); ``observations`` the
observation model file (versioned JSON, relative to the task file) the runtime classifies
with. Leaves end the run in the task's first final state of that kind.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, Literal

from pydantic import Field, model_validator

from dsl.node import Node

TREE_STATE = "tree"
"""The name transitions use to enter the tree."""

# A designed tree is shallow (the designer's depth bound is a handful of elements); this
# bounds recursion on hostile input long before Python's own limit.
MAX_TREE_DEPTH = 32


class TreeNode(Node):
    """A decision node (``element`` and its ``branches``, label -> node) or a leaf
    (``result``)."""

    element: str | None = None
    branches: dict[str, TreeNode] = Field(default_factory=dict)
    result: Literal["success", "failure"] | None = None

    @model_validator(mode="after")
    def _one_kind(self) -> TreeNode:
        if (self.element is None) == (self.result is None):
            raise ValueError("a tree node runs an element (with branches) or is a result "
                             "(success or failure), exactly one of the two")
        if self.element is not None and not self.branches:
            raise ValueError(f"the node of element '{self.element}' has no branches; give "
                             "one per observation label")
        if self.result is not None and self.branches:
            raise ValueError("a result node has no branches")
        return self

    def walk(self, path: str = "root") -> list[tuple[str, TreeNode]]:
        """Every node with its key path, root first: ``root``, ``root.branches.in_hole``,
        ... (the key paths of the task file's source map: a message at one points at that
        node's line)."""
        out: list[tuple[str, TreeNode]] = [(path, self)]
        for label, child in self.branches.items():
            out.extend(child.walk(f"{path}.branches.{label}"))
        return out

    def depth(self) -> int:
        """Decision nodes on the longest path to a leaf."""
        if self.result is not None:
            return 0
        return 1 + max(c.depth() for c in self.branches.values())


class TaskTree(Node):
    """The ``tree`` section: the root node, the initial belief, the observation model."""

    root: TreeNode
    initial_belief: dict[str, float] = Field(default_factory=dict)
    observations: str | None = None

    @model_validator(mode="after")
    def _sane(self) -> TaskTree:
        if self.root.depth() > MAX_TREE_DEPTH:
            raise ValueError(f"the tree is deeper than {MAX_TREE_DEPTH} elements")
        if self.initial_belief:
            bad = [k for k, p in self.initial_belief.items()
                   if not (math.isfinite(p) and 0.0 <= p <= 1.0)]
            if bad:
                raise ValueError(f"belief of '{bad[0]}' is not a probability in [0, 1]")
            total = sum(self.initial_belief.values())
            if abs(total - 1.0) > 1e-6:
                raise ValueError(f"the initial belief sums to {total:g}, not 1")
        return self


    @classmethod
    def from_design(cls, document: Mapping[str, Any],
                    observations: str | None = None) -> TaskTree:
        """The tree of the JSON ``assembly-run design ... -o OUT.json`` writes: the root
        node at its top level, beside its ``initial_belief`` (and the ``format``,
        ``version`` and ``design`` record, which are not the tree's); ``observations``: the
        observation model file the task is to name. Each node keeps only its ``element``
        and ``branches``, or its ``result``."""
        def node(n: Mapping[str, Any]) -> dict[str, Any]:
            if "result" in n:
                return {"result": n["result"]}
            return {"element": n.get("element"),
                    "branches": {label: node(c) for label, c in n.get("branches", {}).items()}}

        return cls.model_validate({"root": node(document),
                                   "initial_belief": dict(document.get("initial_belief", {})),
                                   "observations": observations})


TreeNode.model_rebuild()

__all__ = ["MAX_TREE_DEPTH", "TREE_STATE", "TaskTree", "TreeNode"]
