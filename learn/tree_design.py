"""Design a task sequence tree from a belief over contact states (docs/observation.md).

At each decision node the designer applies, in thought, every element that was tried from
every state the belief holds, and keeps the one of least expected cost over its outcomes
(labels)::

    cost(e | b) = sum_l P(l | b, e) * (a * H(b_l) + b_steps * (1 + steps(b_l)))

``H`` is the entropy of the posterior belief ``b_l`` in bits and ``steps(b_l)`` the expected
number of elements from ``b_l`` to the goal, ``sum_s b_l(s) h(s)``, with ``h`` the least
expected number of elements from each state if the state were seen (value iteration over the
learned transitions; a state from which the goal cannot be reached counts :func:`dead_end`
elements). Mass on a state no trial started from (a safety stop, an unlisted contact) is
counted lost and the rest planned for. Each label becomes a branch, expanded until its
belief is the goal alone (``success``), the declared depth bound is reached (``failure``,
reported), no element applies or the trials lead from none of its states to the goal
(``failure``, reported as stuck) or the branch's probability falls below
:data:`PRUNE_PROBABILITY` (left out: an outcome the tree has no branch for makes the
runtime re-plan).

Nodes are plain JSON: ``{"element": NAME, "branches": {LABEL: node}}`` or
``{"result": "success" | "failure"}``; the tree's root adds ``"initial_belief"``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from dsl.observation_model import (
    Belief,
    ElementObservation,
    ObservationModel,
    next_state_probabilities,
    predict,
)
from learn.errors import ModelError

GOAL_TOLERANCE = 1e-9
"""A belief is "the goal alone" when the goal holds at least 1 - this."""
PRUNE_PROBABILITY = 1e-4
"""A branch reached with less probability than this (from the root) is not expanded."""
TREE_FORMAT = "snapfit.task_tree"
TREE_VERSION = 1


@dataclass(frozen=True)
class Weights:
    """``entropy``: a, per bit; ``steps``: b, per expected element to the goal."""

    entropy: float = 1.0
    steps: float = 1.0


@dataclass
class Node:
    """A designed node with what the text print shows: its belief and, per branch, the
    label's probability given the node was reached."""

    belief: Belief
    element: str | None = None
    result: str | None = None
    cost: float = 0.0
    branches: dict[str, tuple[float, Node]] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        if self.element is None:
            return {"result": self.result}
        return {"element": self.element,
                "branches": {lab: n.to_json() for lab, (_, n) in self.branches.items()}}


@dataclass
class DesignReport:
    """What :func:`design` made: the tree's size, and where its probability mass ends. Each
    ``*_probability`` is a share of the initial belief's mass (the shares sum to 1)."""

    depth: int = 0
    """Elements on the tree's longest path."""
    expected_elements: float = 0.0
    """Elements a run applies, in expectation over the leaves it may end in."""
    success_probability: float = 0.0
    """Mass that reaches a leaf whose belief is the goal alone."""
    depth_bound_probability: float = 0.0
    """Mass cut off by the declared depth bound (a failure leaf)."""
    stuck_probability: float = 0.0
    """Mass where no element applies, or no trial led on to the goal (a failure leaf)."""
    pruned_probability: float = 0.0
    """Mass on outcomes below ``PRUNE_PROBABILITY``, left without a branch (the runtime
    re-plans there)."""
    dead_probability: float = 0.0
    """Mass that reached a state no trial started from (``aborted``, ``unlisted``, ...)."""
    goal_probability: float = 0.0
    """The chance the peg ends in the goal, leaves of every kind counted by their belief
    (an element run at the depth bound may well have inserted, unseen)."""
    nodes: int = 0


def entropy_bits(belief: Belief) -> float:
    return -sum(p * math.log2(p) for p in belief.values() if p > 0)


def dead_end(model: ObservationModel) -> float:
    """Elements counted for a state the goal cannot be reached from: one more than any
    reachable state can need (there are at most that many distinct states)."""
    return float(len(_states(model)) + 1)


def _states(model: ObservationModel) -> set[str]:
    out = {model.goal}
    for e in model.elements.values():
        for r in e.transitions:
            out |= {r.initial_state, r.next_state}
    return out


def steps_to_goal(model: ObservationModel) -> dict[str, float]:
    """h(s): the least expected number of elements from s to the goal, states seen."""
    dead = dead_end(model)
    h = {s: 0.0 if s == model.goal else dead for s in _states(model)}
    for _ in range(10_000):
        change = 0.0
        for s in h:
            if s == model.goal:
                continue
            best = dead
            for e in model.elements.values():
                if s in e.initial_states:
                    p = next_state_probabilities(e, s)
                    best = min(best, 1.0 + sum(q * h[n] for n, q in p.items()))
            change = max(change, abs(best - h[s]))
            h[s] = best
        if change < 1e-12:
            break
    return h


def _cost(outcomes: dict[str, tuple[float, Belief]], h: dict[str, float],
          weights: Weights) -> float:
    return sum(p * (weights.entropy * entropy_bits(post)
                    + weights.steps * (1.0 + sum(q * h[s] for s, q in post.items())))
               for p, post in outcomes.values())


def _same(a: Belief, b: Belief) -> bool:
    keys = set(a) | set(b)
    return all(abs(a.get(k, 0.0) - b.get(k, 0.0)) < 1e-12 for k in keys)


def choose(model: ObservationModel, belief: Belief, weights: Weights,
           h: dict[str, float], avoid: frozenset[str] = frozenset(),
           ) -> tuple[str, dict[str, tuple[float, Belief]], float, float] | None:
    """The element of least expected cost from ``belief`` (name order breaks ties), with its
    outcomes and the mass it leaves untracked; ``None`` if none applies. An element that can
    only leave the belief as it is (no motion, no information) is never chosen.

    Mass on a state the element was never tried from cannot be followed through it (the
    runtime's belief drops it the same way, ``runtime.tree``): it is counted lost, at
    :func:`dead_end` elements, and the outcomes are those of the rest. Without this a
    belief holding a trace of a state only some elements were tried from (the tree runs
    reach a few rare ones) left no element to choose, and the branch ended stuck."""
    best: tuple[str, dict[str, tuple[float, Belief]], float, float] | None = None
    dead = dead_end(model)
    for name in sorted(set(model.elements) - avoid):
        e: ElementObservation = model.elements[name]
        covered = {s: p for s, p in belief.items()
                   if p > 0 and (s in e.initial_states or s == model.goal)}
        kept = sum(covered.values())
        if kept <= 0:
            continue
        lost = max(0.0, 1.0 - kept)
        start = {s: p / kept for s, p in covered.items()}
        outcomes = predict(e, start, absorbing=model.goal)
        if all(_same(post, start) for _, post in outcomes.values()):
            continue
        c = (1.0 - lost) * _cost(outcomes, h, weights) + lost * weights.steps * dead
        if best is None or c < best[2] - 1e-12:
            best = (name, outcomes, c, lost)
    return best


def design(model: ObservationModel, belief: Belief, depth_bound: int = 8,
           weights: Weights | None = None,
           avoid: frozenset[str] = frozenset()) -> tuple[Node, DesignReport]:
    """The tree from ``belief`` (state -> probability) and its figures; ``avoid``: elements
    its root may not run (the runtime's cycle rule, ``runtime.tree_cycles``)."""
    if depth_bound < 0:
        raise ModelError("<design>", f"depth bound must be >= 0, got {depth_bound}")
    total = sum(belief.values())
    if not belief or total <= 0 or any(p < 0 for p in belief.values()):
        raise ModelError("<design>", "the initial belief must hold probabilities >= 0 with a "
                         "positive sum (the model has no initial concept? give one)")
    start = {s: p / total for s, p in sorted(belief.items()) if p > 0}
    w = weights or Weights()
    h = steps_to_goal(model)
    for s in start:
        h.setdefault(s, dead_end(model))
    report = DesignReport()

    tried = {s for e in model.elements.values() for s in e.initial_states} | {model.goal}

    def expand(b: Belief, depth: int, reach: float) -> Node:
        report.nodes += 1
        report.depth = max(report.depth, depth)
        dead = sum(p for s, p in b.items() if s not in tried)
        if dead > 0:
            # No trial started there (a safety stop, an unlisted contact): nothing to plan
            # from; that mass is lost, the tree goes on for the rest.
            report.dead_probability += reach * dead
            report.expected_elements += reach * dead * depth
            rest = {s: p for s, p in b.items() if s in tried}
            if not rest:
                return Node(b, result="failure")
            reach *= 1.0 - dead
            b = {s: p / (1.0 - dead) for s, p in rest.items()}
        if b.get(model.goal, 0.0) >= 1.0 - GOAL_TOLERANCE:
            report.success_probability += reach
            report.goal_probability += reach * b.get(model.goal, 0.0)
            report.expected_elements += reach * depth
            return Node(b, result="success")
        # From none of the belief's states did any trial lead on to the goal: do not wander.
        hopeless = all(h.get(s, dead_end(model)) >= dead_end(model) for s in b)
        chosen = (choose(model, b, w, h, avoid if depth == 0 else frozenset())
                  if depth < depth_bound and not hopeless else None)
        if chosen is None:
            report.goal_probability += reach * b.get(model.goal, 0.0)
            if depth >= depth_bound:
                report.depth_bound_probability += reach
            else:
                report.stuck_probability += reach
            report.expected_elements += reach * depth
            return Node(b, result="failure")
        name, outcomes, cost, lost = chosen
        node = Node(b, element=name, cost=cost)
        if lost > 0:
            report.dead_probability += reach * lost
            report.expected_elements += reach * lost * (depth + 1)
            reach *= 1.0 - lost
        # The likeliest label is never pruned: an element node needs a branch (the text
        # syntax has no element without one), and its outcome is the likeliest there.
        keep = max(outcomes, key=lambda lab: (outcomes[lab][0], lab))
        for lab, (p, post) in sorted(outcomes.items()):
            if reach * p < PRUNE_PROBABILITY and lab != keep:
                report.pruned_probability += reach * p
                report.goal_probability += reach * p * post.get(model.goal, 0.0)
                report.expected_elements += reach * p * (depth + 1)
                continue
            node.branches[lab] = (p, expand(post, depth + 1, reach * p))
        return node

    return expand(start, 0, 1.0), report


def replan(model: ObservationModel, belief: Belief, depth: int,
           weights: Weights | None = None,
           avoid: frozenset[str] = frozenset()) -> dict[str, Any]:
    """The JSON node of a tree designed online from the runtime's current belief (its
    root running none of ``avoid``)."""
    node, _ = design(model, belief, depth, weights, avoid)
    return node.to_json()


def tree_document(root: Node, report: DesignReport, weights: Weights,
                  depth_bound: int, model_path: str) -> dict[str, Any]:
    """The versioned JSON the runtime reads: the root node plus ``initial_belief``, and
    ``design`` (how it was made and its figures)."""
    return {"format": TREE_FORMAT, "version": TREE_VERSION,
            "initial_belief": root.belief, **root.to_json(),
            "design": {"observations": model_path, "weights": [weights.entropy, weights.steps],
                       "depth_bound": depth_bound, **report_figures(report)}}


def report_figures(report: DesignReport) -> dict[str, float | int]:
    return {"depth": report.depth, "expected_elements": round(report.expected_elements, 4),
            "success_probability": round(report.success_probability, 6),
            "depth_bound_probability": round(report.depth_bound_probability, 6),
            "stuck_probability": round(report.stuck_probability, 6),
            "pruned_probability": round(report.pruned_probability, 6),
            "dead_probability": round(report.dead_probability, 6),
            "goal_probability": round(report.goal_probability, 6), "nodes": report.nodes}


def _belief_text(b: Belief) -> str:
    return ", ".join(f"{s} {p:.2f}" for s, p in sorted(b.items(), key=lambda kv: -kv[1]))


def tree_text(root: Node) -> str:
    """The tree as an indented print: each element, then its labels with their probability
    and the belief after them."""
    lines = [f"initial belief: {_belief_text(root.belief)}"]

    def walk(node: Node, indent: str) -> None:
        if node.element is None:
            return
        lines.append(f"{indent}{node.element}")
        for lab, (p, child) in node.branches.items():
            head = f"{indent}  {lab} (p {p:.3f}; {_belief_text(child.belief)}) -> "
            if child.element is None:
                lines.append(f"{head}{child.result}")
            else:
                lines.append(head.rstrip())
                walk(child, indent + "    ")

    if root.element is None:
        lines.append(str(root.result))
    walk(root, "")
    return "\n".join(lines)
