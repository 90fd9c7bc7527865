"""Running a task sequence tree (``dsl.trees``) with the state machine's executor.

The tree's states are written out by ``dsl.tree_lowering`` (``tree:ELEMENT``, then
``tree:ELEMENT:settle``); the executor asks a :class:`TreeRouter` at every transition
where to go. When an element's settle ends, the router takes the element's sensed outcome
(the series of ``Fy``, ``Fz`` and ``Mtheta``, the forces along those outputs, sampled by
``dsl.observation_model.element_samples``: the rule the preparatory trials record by, so
the features are the ones the model learned from), has it classified (a
:class:`Classifier`: the observation model's cluster label), records the element, how it
ended, its features, the label and the belief, and takes the branch of that label: the
next element's state, or a leaf's final state. (The classification waits for the settle's
end because the tick that ended the element is recorded under the next state.)

Belief (with an observation model, ``observations``): over contact states, starting from
the tree's initial belief; after each label it moves to the element's next states,
``dsl.observation_model.update_belief`` with the model's transitions and its left-out
label counts (its confusion): exactly the designer's arithmetic, so on a planned,
believable label the router's belief is the one the tree's branch was designed for. A
label that is likely wrong (:meth:`TreeRouter.trust` below ``likely_wrong``,
:data:`LIKELY_WRONG_P`) says the belief (or the label) is wrong: the belief is then
updated from a prior widened by :data:`DOUBT_SPREAD` (that share of it spread evenly over
every state the element was tried from), so the label's own evidence names where the peg
may be even when the old belief could not explain it. Mass on a state no trial started
from (a dead end of the model) cannot be tracked and is dropped.

With a :class:`PoseSense` (``pose``, wired by ``snapfit.tree_wiring`` for the peg scene:
``snapfit.pose_sense``) the belief is kept by it, jointly with what the measured poses say
of the part: each state's move by the label (``P(label, next | state)``, the model's, as
above) is weighed by whether the measured pose at the element's end (the last sample of
each channel) can be in the next state; a label whose move the pose contradicts (its
probability times the share of the moved belief the pose leaves) is doubted as above, and
one no move explains restarts the belief from the pose alone. Its goal test is then the
verdict (the model's, if any, is not asked).

The verdict (with a model that has one, ``ObservationModel.goal_check``): the sensed test
of the goal, asked after every element on the element's last samples (``dsl.goal_check``).
In ends the run in success whatever the branch; out drops the goal from the belief, and a
success leaf it does not confirm is treated as a label gone wrong (re-planned; without a
hook, the run fails). ``misclassify`` swaps labels only: the test is not the classifier.

Re-planning (the hook :data:`Replanner`, the designer, wired by ``snapfit.tree_wiring``):
when a label is one the node has no branch for, or when the belief says the label was
likely wrong (its trust, the probability that it is right, below ``likely_wrong``). The
run goes on with the subtree the hook designs from the current belief; without a hook an
unplanned label fails the run (and a doubted one follows its planned branch). And when
the element the tree chooses next would go round a cycle the run has just been round
(``runtime.tree_cycles``: the same elements and labels back to the same measured pose),
the hook is asked for a subtree that avoids it (``replan_reason`` ``cycle``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dsl.model import Task
from dsl.observation_model import (
    ElementObservation,
    ObservationModel,
    element_samples,
    predict,
    update_belief,
)
from dsl.sampling import whole_periods
from dsl.tree_lowering import element_of, element_state, final_of
from dsl.trees import TreeNode
from runtime.trace import StateVisit, Trace
from runtime.tree_cycles import cycling
from runtime.tree_sensing import CHANNELS, Classifier, PoseSense, channel_column, features

DOUBT_SPREAD = 0.3
"""When a label is likely wrong, the share of the prior spread evenly over every state
the element was tried from before the update (the rest keeps the old belief): enough that
the label's own evidence wins over a belief that could not explain it."""
LIKELY_WRONG_P = 0.5
"""A label is taken as likely wrong when the probability that it is right is below this:
``trust = p (1 - e) / (p (1 - e) + e / (L - 1))``, with ``p`` the label's probability from
the belief before it (``P(label | belief, element)``), ``e`` the element's classification
error rate (1 - its leave-one-out accuracy in the model, at least :data:`MIN_ERROR_RATE`)
and ``L`` its number of labels (a wrong label is one of the other L - 1). Then the router
re-plans from the belief after it: the planned branch was designed for a belief that
this label makes improbable. A rare but believable outcome (p = 2 % among 12 labels at a
5 % error rate: trust 0.8) is followed as planned; one the belief cannot explain (p = 0)
never is."""
MIN_ERROR_RATE = 0.01
"""The least classification error rate assumed (a model whose LOOCV was perfect still
errs on outcomes unlike its trials)."""
MAX_TREE_ELEMENTS = 30
"""A run of a tree fails after this many elements (a re-planning that never converges)."""


Replanner = Callable[[Mapping[str, float], list[dict[str, Any]], frozenset[str]],
                     TreeNode | None]
"""The re-plan hook: (belief, the records so far, the elements to avoid as the next
choice) -> a new subtree to go on with, or None (the run fails, or goes on with its
planned branch if it had one). Wired by the caller to the tree designer."""


@dataclass
class TreeRouter:
    """Chooses each next state of a lowered tree (module docstring). One per run."""

    task: Task
    classify: Classifier
    replan: Replanner | None = None
    observations: ObservationModel | None = None
    """The observation model: the belief is tracked with it, and the series are sampled at
    its ``sample_period_s`` (without it, every control tick)."""
    pose: PoseSense | None = None
    """What the kinematics say of the state: with it the belief keeps only the states the
    measured pose allows, and the goal is its test (not the model's)."""
    misclassify: float = 0.0
    """For testing: the probability of swapping each label for another of the node's
    branch labels (``--misclassify P``), drawn from ``seed``."""
    seed: int = 0
    likely_wrong: float = LIKELY_WRONG_P
    records: list[dict[str, Any]] = field(default_factory=list)

    def __post_init__(self) -> None:
        period = self.task.robot.control_period_s
        om = self.observations
        every = whole_periods(om.sample_period_s, period) if om is not None else 1
        assert every is not None, "snapfit.tree_wiring refuses the model's sample period"
        self.decimate = every
        self.reset()

    def reset(self) -> None:
        """Back to the root, before a run."""
        assert self.task.tree is not None
        self.node: TreeNode = self.task.tree.root
        self.belief: dict[str, float] = dict(self.task.tree.initial_belief)
        self.label: str | None = None
        self.p_label = 1.0
        self.pending: StateVisit | None = None
        self.goal_sensed: bool | None = None
        self.records = []
        self.failure: str | None = None
        if self.pose is not None:
            self.pose.reset()
        # Its own stream (the episode's seed, spawned apart), so swaps do not move the
        # physics' or the sensor's random draws.
        self.rng = np.random.default_rng([self.seed, 0x7EE])

    def _series(self, trace: Trace, visit: StateVisit) -> dict[str, np.ndarray]:
        time_s = trace.column("time_s")
        return {ch: element_samples(time_s, trace.column(channel_column(ch)),
                                    visit.t_start_s, visit.t_end_s, self.decimate)
                for ch in CHANNELS if channel_column(ch) in trace.columns}

    def route(self, visit: StateVisit, target: str, trace: Trace,
              rows: tuple[int, int]) -> str | None:
        """The state to enter instead of ``target`` on leaving ``visit``, or None (go on
        to ``target``). ``rows``: the trace rows of the visit (start, stop)."""
        which = element_of(visit.name)
        if which is None:
            return None
        element, settled = which
        if not settled:
            # Its timeout is the lowering's failure, not an observation.
            self.pending = visit if visit.element_end != "other" else None
            return None
        if self.pending is not None:
            self._observe(element, self.pending, trace)
            self.pending = None
        return self._branch()

    def _observe(self, element: str, visit: StateVisit, trace: Trace) -> None:
        series = self._series(trace, visit)
        end = {ch: float(x[-1]) for ch, x in series.items() if len(x)}
        said = self.classify(element, series)
        self.label = self._maybe_swapped(said)
        p = self._track(element, self.label, end)
        self.p_label = self.trust(element, p)
        self.goal_sensed = (self.pose.goal(end, self.belief) if self.pose is not None
                            else self._sense_goal(series))
        self.records.append({
            "element": element, "t_start_s": round(visit.t_start_s, 6),
            "t_end_s": round(visit.t_end_s, 6), "element_end": visit.element_end,
            "features": {k: round(v, 6) for k, v in features(series).items()},
            "label": self.label, "planned": self.label in self.node.branches,
            "label_probability": round(p, 6), "label_trust": round(self.p_label, 6),
            "end": {ch: round(v, 6) for ch, v in end.items()},
            "belief": {s: round(p, 6) for s, p in self.belief.items()}})
        if self.label != said:
            self.records[-1]["swapped_from"] = said
        if self.goal_sensed is not None:
            self.records[-1]["goal_sensed"] = self.goal_sensed

    def _sense_goal(self, series: Mapping[str, np.ndarray]) -> bool | None:
        """The model's sensed test of the goal on the element's series (None without
        one). When it says out, the belief's goal mass goes: the peg is measured not in."""
        om = self.observations
        if om is None or om.goal_check is None:
            return None
        inside = om.goal_check.inside(series)
        if not inside and self.belief.get(om.goal, 0.0) > 0.0:
            rest = {s: p for s, p in self.belief.items() if s != om.goal and p > 0.0}
            total = sum(rest.values())
            # All of it on the goal: where the peg is instead is unknown; the states the
            # element was tried from (where it can go on from) are as good as any.
            self.belief = ({s: p / total for s, p in rest.items()} if total > 0 else
                           dict.fromkeys(sorted(el.initial_states),
                                         1.0 / len(el.initial_states))
                           if (el := om.elements.get(self.node.element or "")) else {})
        return inside

    def trust(self, element: str, p_label: float) -> float:
        """The probability that a label of probability ``p_label`` (from the belief) is
        right (:data:`LIKELY_WRONG_P`); 1 without a model."""
        om = self.observations
        if om is None or element not in om.elements:
            return 1.0
        el = om.elements[element]
        err = max(1.0 - el.loocv_accuracy, MIN_ERROR_RATE)
        right = p_label * (1.0 - err)
        wrong = err / max(len(el.labels) - 1, 1)
        return right / (right + wrong)

    def _track(self, element: str, label: str, end: Mapping[str, float]) -> float:
        """Move the belief on by ``label`` (and, with a :class:`PoseSense`, by the
        measured pose ``end``); return P(label | the belief before it), times the share of
        the moved belief the pose leaves possible."""
        om = self.observations
        if om is None or element not in om.elements:
            return 1.0
        el = om.elements[element]
        known = {s: p for s, p in self.belief.items()
                 if p > 0 and (s in el.initial_states or s == om.goal)}
        total = sum(known.values())
        known = {s: p / total for s, p in known.items()} if total > 0 else {}
        p_label = predict(el, known, 0.0, om.goal).get(label, (0.0, {}))[0] if known else 0.0
        widened = self.trust(element, p_label) < self.likely_wrong
        if widened:
            known = self._widened(el, known)
        if self.pose is None:
            after = update_belief(el, known, label, 0.0, om.goal)
            if after:
                self.belief = after
            return p_label
        moves = self._moves(el, known, label)
        after, kept = self.pose.update(known, moves, end, commit=False)
        if not widened and self.trust(element, p_label * kept) < self.likely_wrong:
            # The pose rules out where the label says the peg went: doubt the belief.
            known = self._widened(el, known)
            moves = self._moves(el, known, label)
            after, _ = self.pose.update(known, moves, end, commit=False)
        plannable = set(self._model_states())
        if any(s in plannable for s in after):
            self.pose.update(known, moves, end)
        else:  # no move explains the pose, or only to states no element was tried from
            # (`unlisted`): where the pose alone allows, the part where the elements
            # before measured it (it does not move)
            after = self.pose.restart(sorted(plannable), end, held=known)
        if after:
            self.belief = after
        return p_label * kept

    def _moves(self, el: ElementObservation, known: Mapping[str, float],
               label: str) -> dict[str, dict[str, float]]:
        """``P(label, next | state)`` for each state of ``known``, by the model."""
        om = self.observations
        assert om is not None
        out: dict[str, dict[str, float]] = {}
        for s in known:
            got = predict(el, {s: 1.0}, 0.0, om.goal).get(label)
            if got is not None:
                out[s] = {n: got[0] * q for n, q in got[1].items()}
        return out

    @staticmethod
    def _widened(el: ElementObservation, known: dict[str, float]) -> dict[str, float]:
        """``known`` with :data:`DOUBT_SPREAD` of it spread over the element's starts."""
        even = DOUBT_SPREAD / len(el.initial_states)
        widened = {s: (1.0 - DOUBT_SPREAD) * p for s, p in known.items()}
        for s in el.initial_states:
            widened[s] = widened.get(s, 0.0) + even
        return widened

    def _model_states(self) -> list[str]:
        om = self.observations
        assert om is not None
        states = {om.goal}
        for el in om.elements.values():
            states |= set(el.initial_states)
        return sorted(states)

    def _replanned(self, nxt: TreeNode | None, reason: str,
                   avoid: frozenset[str] = frozenset()) -> TreeNode | None:
        """The re-plan hook's subtree from the current belief (marked with ``reason``), or
        ``nxt`` without a hook or when it has none. With ``avoid``, only a subtree that
        runs another element first is taken."""
        if self.replan is None:
            return nxt
        new = self.replan(dict(self.belief), list(self.records), avoid)
        if new is None or (avoid and (new.element is None or new.element in avoid)):
            return nxt
        self.records[-1]["replanned"] = True
        self.records[-1]["replan_reason"] = reason
        return new

    def _drop_goal(self) -> None:
        """A success leaf the kinematic goal test does not confirm: the belief without the
        goal (as the model's goal test drops it, :meth:`_sense_goal`), or, when the goal
        held it all, the states the pose allows; so the re-plan presses or searches on
        instead of ending at the same leaf."""
        om = self.observations
        if om is None or self.pose is None:
            return
        rest = {s: p for s, p in self.belief.items() if s != om.goal and p > 0.0}
        total = sum(rest.values())
        if total > 0:
            self.belief = {s: p / total for s, p in rest.items()}
        elif self.records and "end" in self.records[-1]:
            states = [s for s in self._model_states() if s != om.goal]
            self.belief = self.pose.restart(states, self.records[-1]["end"]) or self.belief
        self.records[-1]["belief"] = {s: round(p, 6) for s, p in self.belief.items()}

    def _maybe_swapped(self, label: str) -> str:
        if self.misclassify <= 0.0 or self.rng.random() >= self.misclassify:
            return label
        others = sorted(k for k in self.node.branches if k != label)
        return others[int(self.rng.integers(len(others)))] if others else label

    def _branch(self) -> str:
        label = self.label or ""
        nxt = self.node.branches.get(label)
        doubt = self.p_label < self.likely_wrong
        # With a sensed test of the goal the verdict is its: in is success whatever the
        # branch (the element that hit the bound included: it was the end), and a success
        # leaf the test does not confirm is a label gone wrong.
        if self.goal_sensed:
            return final_of(self.task, "success")
        if len(self.records) >= MAX_TREE_ELEMENTS:
            self.failure = f"the tree ran {len(self.records)} elements without an end"
            return final_of(self.task, "failure")
        unconfirmed = (self.goal_sensed is False and nxt is not None
                       and nxt.result == "success")
        # A failure leaf is the designer's depth bound (or a belief it found stuck): the
        # belief there is not lost, so the run re-plans from it as from an unplanned label.
        failure_leaf = nxt is not None and nxt.result == "failure"
        if unconfirmed and self.pose is not None:
            self._drop_goal()
        if nxt is None or doubt or failure_leaf or unconfirmed:
            nxt = self._replanned(nxt, "unplanned" if nxt is None else "failure_leaf"
                                  if failure_leaf else "goal_not_sensed" if unconfirmed
                                  else "doubt")
        if (self.pose is not None and not unconfirmed and self.goal_sensed is False
                and nxt is not None and nxt.result == "success"):
            # A re-planned success leaf the kinematic goal test does not confirm either.
            unconfirmed = True
            self._drop_goal()
            nxt = self._replanned(nxt, "goal_not_sensed")
        if unconfirmed and nxt is not None and nxt.result == "success":
            self.failure = "the tree reached a success leaf but the goal is not sensed"
            return final_of(self.task, "failure")
        if nxt is None:
            self.failure = (f"the tree has no branch for label '{label}' after "
                            f"{self.node.element}")
            return final_of(self.task, "failure")
        if nxt.result == "failure":
            # What ends the run is the tree, not the settle's exit the verdict names else.
            again = " and no re-plan went on from it" if self.replan is not None else ""
            self.failure = (f"the tree reached a failure leaf after {self.node.element} "
                            f"(label '{label}'){again}")
        if nxt.result is not None:
            return final_of(self.task, nxt.result)
        if nxt.element is not None and cycling(self.records, nxt.element):
            # the same elements and labels brought the peg back where it was: go round
            # again and it will again; the designer's next best from here instead
            nxt = self._replanned(nxt, "cycle", frozenset({nxt.element})) or nxt
        self.node = nxt
        return element_state(nxt.element or "")

    def summary(self) -> dict[str, Any]:
        """The tree's part of the run summary: each element run, and any failure."""
        out: dict[str, Any] = {"elements": list(self.records),
                               "n_elements": len(self.records)}
        if self.failure is not None:
            out["failure"] = self.failure
        return out


__all__ = [
    "DOUBT_SPREAD",
    "LIKELY_WRONG_P",
    "MAX_TREE_ELEMENTS",
    "MIN_ERROR_RATE",
    "Replanner",
    "TreeRouter",
]
