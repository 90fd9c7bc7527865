"""Running a task sequence tree (``dsl.trees``) with the state machine's executor.

The tree's states are written out by ``dsl.tree_lowering`` (``tree:ELEMENT``, then
``tree:ELEMENT:settle``); the executor asks a :class:`TreeRouter` at every transition
where to go. When an element's state ends, the router takes the element's sensed outcome
(the series of ``Fy``, ``Fz`` and ``Mtheta``, the forces along those outputs, over the
element's ticks), has it classified (a :class:`Classifier`: the observation model's
cluster label) and records the element, how it ended, its features (mean and standard
deviation per channel), the label and the belief. When the settle state ends, it takes
the branch of that label: the next element's state, or a leaf's final state. A label the
tree did not plan for goes to the re-plan hook (:data:`Replanner`, the designer, online)
when one is given, else the run fails there, saying so.

Belief: over the tree's contact states, starting from its initial belief. Without a
confusion matrix it is the initial belief restricted, after each label, to the states
the classifier's ``states_for(element, label)`` names (when it has one); with
``confusion`` (``P(label | state)`` per element) it is Bayes' rule (``update_belief``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from dsl.model import Task
from dsl.tree_lowering import element_of, element_state, final_of
from dsl.trees import TreeNode
from runtime.trace import StateVisit, Trace

CHANNELS = ("Fy", "Fz", "Mtheta")
"""The sensed series an observation is made of (forces along the outputs y, z, theta)."""


class Classifier(Protocol):
    """The observation model's classification: element name and its sensed series
    (channel -> samples over the element, SI) -> cluster label."""

    def __call__(self, element: str, series: Mapping[str, np.ndarray]) -> str: ...


Replanner = Callable[[Mapping[str, float], list[dict[str, Any]]], TreeNode | None]
"""The re-plan hook: (belief, the records so far) -> a new subtree to go on with, or None
(the run fails). Wired by the caller to the tree designer."""

Confusion = Mapping[str, Mapping[str, Mapping[str, float]]]
"""``confusion[element][state][label]``: P(the classifier says label | the element was run
from contact state ``state``)."""


def features(series: Mapping[str, np.ndarray]) -> dict[str, float]:
    """Mean and standard deviation per channel: ``Fy_mean``, ``Fy_std``, ... [N, N m]."""
    out: dict[str, float] = {}
    for ch, x in series.items():
        x = np.asarray(x, dtype=float)
        out[f"{ch}_mean"] = float(x.mean()) if x.size else 0.0
        out[f"{ch}_std"] = float(x.std()) if x.size else 0.0
    return out


def update_belief(belief: Mapping[str, float], likelihood: Mapping[str, float]
                  ) -> dict[str, float]:
    """Bayes: ``b'(s) ~ b(s) * P(label | s)``; unchanged when no state explains the label."""
    post = {s: p * likelihood.get(s, 0.0) for s, p in belief.items()}
    total = sum(post.values())
    if total <= 0.0:
        return dict(belief)
    return {s: p / total for s, p in post.items() if p > 0.0}


@dataclass
class TreeRouter:
    """Chooses each next state of a lowered tree (module docstring). One per run."""

    task: Task
    classify: Classifier
    replan: Replanner | None = None
    confusion: Confusion | None = None
    misclassify: float = 0.0
    """For testing: the probability of swapping each label for another of the node's
    branch labels (``--misclassify P``), drawn from ``seed``."""
    seed: int = 0
    records: list[dict[str, Any]] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        """Back to the root, before a run."""
        assert self.task.tree is not None
        self.node: TreeNode = self.task.tree.root
        self.belief: dict[str, float] = dict(self.task.tree.initial_belief)
        self.label: str | None = None
        self.records = []
        self.failure: str | None = None
        # Its own stream (the episode's seed, spawned apart), so swaps do not move the
        # physics' or the sensor's random draws.
        self.rng = np.random.default_rng([self.seed, 0x7EE])

    def _series(self, trace: Trace, rows: tuple[int, int]) -> dict[str, np.ndarray]:
        table = trace.table()[rows[0]:rows[1]]
        return {ch: table[:, trace.columns.index(f"f_{ch}")] for ch in CHANNELS
                if f"f_{ch}" in trace.columns}

    def route(self, visit: StateVisit, target: str, trace: Trace,
              rows: tuple[int, int]) -> str | None:
        """The state to enter instead of ``target`` on leaving ``visit``, or None (go on
        to ``target``). ``rows``: the trace rows of the visit (start, stop)."""
        which = element_of(visit.name)
        if which is None:
            return None
        element, settled = which
        if not settled:
            if visit.element_end == "other":
                return None  # its timeout: the lowering's failure, not an observation
            series = self._series(trace, rows)
            said = self.classify(element, series)
            self.label = self._maybe_swapped(said)
            if self.confusion is not None and element in self.confusion:
                like = {s: float(self.confusion[element].get(s, {}).get(self.label, 0.0))
                        for s in self.belief}
                self.belief = update_belief(self.belief, like)
            self.records.append({
                "element": element, "t_start_s": round(visit.t_start_s, 6),
                "t_end_s": round(visit.t_end_s, 6), "element_end": visit.element_end,
                "features": {k: round(v, 6) for k, v in features(series).items()},
                "label": self.label, "planned": self.label in self.node.branches,
                "belief": {s: round(p, 6) for s, p in self.belief.items()}})
            if self.label != said:
                self.records[-1]["swapped_from"] = said
            return None
        return self._branch()

    def _maybe_swapped(self, label: str) -> str:
        if self.misclassify <= 0.0 or self.rng.random() >= self.misclassify:
            return label
        others = sorted(k for k in self.node.branches if k != label)
        return others[int(self.rng.integers(len(others)))] if others else label

    def _branch(self) -> str:
        label = self.label or ""
        nxt = self.node.branches.get(label)
        if nxt is None and self.replan is not None:
            nxt = self.replan(dict(self.belief), list(self.records))
            if nxt is not None:
                self.records[-1]["replanned"] = True
        if nxt is None:
            self.failure = (f"the tree has no branch for label '{label}' after "
                            f"{self.node.element}")
            return final_of(self.task, "failure")
        if nxt.result is not None:
            return final_of(self.task, nxt.result)
        self.node = nxt
        return element_state(nxt.element or "")

    def summary(self) -> dict[str, Any]:
        """The tree's part of the run summary: each element run, and any failure."""
        out: dict[str, Any] = {"elements": list(self.records),
                               "n_elements": len(self.records)}
        if self.failure is not None:
            out["failure"] = self.failure
        return out


__all__ = ["CHANNELS", "Classifier", "Confusion", "Replanner", "TreeRouter", "features",
           "update_belief"]
