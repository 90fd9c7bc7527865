"""What the robot's own kinematics say about a peg-in-hole tree's contact state.

The arm measures its flange, so the peg's pose (the outputs ``y``, ``z``, ``theta``, in
the NOMINAL hole frame) is known; the part's pose is known only to lie within the task's
declared uncertainty (``part_y``, ``part_z``, ``part_theta``). :mod:`sim.peg_regions`
gives the region of the peg's bottom centre each contact state allows, in the part's
frame. The router's belief (``runtime.tree``) is kept here over pairs (contact state,
candidate part pose): a grid over the declared box (:func:`sim.peg_regions.part_grid`), a
uniform prior on it (the declared distribution). After every element, on its last sample:

- :meth:`PegPoseSense.update`: the model's move (``P(label, next | state)``) carries each
  state's part posterior to the next states, and a pair whose region the measured pose is
  not in goes (a likelihood of zero). The part does not move, so what one element
  measured narrows the others: a first Downward that stopped on the top surface fixes the
  part's height to a tenth of a millimetre, and a later slide that ended at that height
  cannot be in the slot; a peg measured farther from the nominal hole than the part can be
  offset is on that side of it;
- :meth:`PegPoseSense.goal`: the sensed goal test: the peg presses down (``Fz`` at least
  :data:`GOAL_PRESS_N`) where the floor is, for at least :data:`GOAL_SHARE` of the part
  posterior, and for at least :data:`GOAL_EVIDENCE` of the part poses that explain the
  pose at all, judged from the part posterior before the element. Never the simulator's
  truth.

Built only for the ``peg_in_hole`` scene with uniform (or fixed) part uncertainties;
otherwise :func:`pose_sense` gives None and the router runs as before
(docs/peg_tree.md, "Kinematic sensing").
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from dsl.model import Distribution, Task
from sim.peg_contacts import GOAL, UNLISTED, HoleShape
from sim.peg_regions import Boxes, PartPoses, part_grid, possible, regions
from sim.peg_truth import shape_of
from snapfit.episode import peg_params_of

GOAL_PRESS_N = 5.0
"""The least force along z [N] (pressing down) at an element's end for the goal to be
sensed: Downward presses up to its 10 N stop, so a peg on the floor reads 10 N there; the
slides and turns press with 2 N only, and a peg hovering in the slot reads about 0. Below
it the goal is not confirmed (a success leaf re-plans; the next Downward presses)."""
GOAL_SHARE = 0.5
"""The share of the part posterior for which the pressing peg must be at the floor."""
GOAL_EVIDENCE = 0.05
"""... and, judged before the element moved the belief (so that a label that put the
belief on the goal cannot vouch for itself), the least share of the part poses that
explain the measured pose at all (in any state's region) that put it on the floor, the
part posterior taken over the belief's states other than the goal. A peg
on the floor, from a uniform part prior: 0.2 or more (the floor's band of heights against
the slot's); a peg wedged 1 mm above it after labels that pinned the part's height wrong
(seed 254 of the peg tree): 0.006."""

Posterior = dict[str, np.ndarray]
"""For each contact state with belief, the weights of the candidate part poses given it
(summing to 1)."""


def _bounds(d: Distribution | None) -> tuple[float, float] | None:
    if d is None:
        return (0.0, 0.0)
    if d.kind == "uniform":
        return (d.params_si[0], d.params_si[1])
    if d.kind == "fixed":
        return (d.params_si[0], d.params_si[0])
    return None  # unbounded: nothing is ruled out


@dataclass
class PegPoseSense:
    """The peg scene's state regions and the candidate part poses (module docstring).
    ``posterior``: the run's part posterior given each state (reset per run)."""

    shape: HoleShape
    parts: PartPoses
    regions: Mapping[str, Boxes]
    posterior: Posterior = field(default_factory=dict)
    before: np.ndarray | None = None
    """The part posterior the last committed update started from, over its states other
    than the goal (None: uniform)."""

    def reset(self) -> None:
        self.posterior = {}
        self.before = None

    def _ok(self, state: str, end: Mapping[str, float]) -> np.ndarray:
        """Which candidate part poses allow ``state`` at the measured ``end``. A contact
        set the table does not list (``unlisted``), or an end without the pose, rules
        nothing out; a state the geometry does not know is none the peg can be in
        (``aborted``: the trials' safety stop, and this element was not stopped)."""
        region = self.regions.get(state)
        if region is None:
            return np.full(len(self.parts), state == UNLISTED.id)
        if "y" not in end or "z" not in end:
            return np.ones(len(self.parts), dtype=bool)
        return possible(region, end["y"], end["z"], end.get("theta", 0.0), self.parts,
                        self.shape.peg_radius_m)

    def _part(self, belief: Mapping[str, float]) -> np.ndarray:
        """The part posterior over every state of ``belief`` (uniform where none)."""
        out = np.zeros(len(self.parts))
        for s, p in belief.items():
            if s in self.posterior:
                out += p * self.posterior[s]
        total = out.sum()
        return out / total if total > 0 else np.full(len(self.parts), 1.0 / len(self.parts))

    def update(self, prior: Mapping[str, float], moves: Mapping[str, Mapping[str, float]],
               end: Mapping[str, float],
               commit: bool = True) -> tuple[dict[str, float], float]:
        """The belief after an element run from ``prior`` whose model move from each state
        is ``moves[state][next]`` (``P(label, next | state)``), measured at ``end``; and
        the share of the moved belief on the states the pose leaves possible (for some part
        pose: how much of what the label said the pose contradicts, not how much it
        narrowed the part). Empty (and 0) when the pose rules out every pair. ``commit``:
        keep the new part posterior."""
        fallback = self._part(prior)
        weights: dict[str, np.ndarray] = {}
        moved = 0.0
        for s, p in prior.items():
            given = self.posterior.get(s, fallback)
            for nxt, q in moves.get(s, {}).items():
                if p * q > 0:
                    moved += p * q
                    weights[nxt] = weights.get(nxt, 0.0) + p * q * given
        kept: dict[str, np.ndarray] = {}
        share = 0.0  # the moved mass of the states the pose leaves possible
        for nxt, w in weights.items():
            allowed = w * self._ok(nxt, end)
            if allowed.sum() > 0:
                kept[nxt] = allowed
                share += float(w.sum())
        mass = sum(float(w.sum()) for w in kept.values())
        if mass <= 0.0 or moved <= 0.0:
            return {}, 0.0
        if commit:
            self.posterior = {s: w / w.sum() for s, w in kept.items()}
            # what the states other than the goal said of the part: a goal believed
            # before must not vouch for the goal now
            self.before = self._part({s: p for s, p in prior.items() if s != GOAL})
        return {s: float(w.sum()) / mass for s, w in sorted(kept.items())}, share / moved

    def restart(self, states: list[str], end: Mapping[str, float],
                held: Mapping[str, float] | None = None) -> dict[str, float]:
        """Where the pose alone allows, when no move explains it: each of ``states``
        weighed by the share of the part poses that allow it. The part does not move, so
        with ``held`` (the belief the element started from) the part poses are those its
        part posterior holds (what the earlier elements measured of the part); where that
        allows no state at this pose, or without ``held``, the uniform prior."""
        if not states:
            return {}
        even = dict.fromkeys(states, 1.0 / len(states))
        stay = {s: {s: 1.0} for s in states}
        if held:
            part = self._part(held)
            self.posterior = dict.fromkeys(states, part)
            after = self.update(even, stay, end)[0]
            if after:
                return after
        self.posterior = {}
        return self.update(even, stay, end)[0]

    def goal(self, end: Mapping[str, float], belief: Mapping[str, float]) -> bool | None:
        """The goal is sensed (module docstring); None without the pose or the force."""
        if "z" not in end or "Fz" not in end:
            return None
        if end["Fz"] < GOAL_PRESS_N:
            return False
        on_floor = self._ok(GOAL, end)
        if float(self._part(belief) @ on_floor) < GOAL_SHARE:
            return False
        before = (self.before if self.before is not None
                  else np.full(len(self.parts), 1.0 / len(self.parts)))
        explained = np.zeros(len(self.parts), dtype=bool)
        for state in self.regions:
            explained |= self._ok(state, end)
        seen = float(before @ explained)
        return seen > 0.0 and float(before @ on_floor) >= GOAL_EVIDENCE * seen


def pose_sense(task: Task) -> PegPoseSense | None:
    """The kinematic sense of ``task`` (None for another scene or an unbounded part)."""
    if task.scene.name != "peg_in_hole":
        return None
    u = task.scene.uncertainties
    y, z, theta = (_bounds(u.get(k)) for k in ("part_y", "part_z", "part_theta"))
    if y is None or z is None or theta is None:
        return None
    shape = shape_of(peg_params_of(task))
    return PegPoseSense(shape, part_grid(y, z, theta), regions(shape))


__all__ = ["GOAL_EVIDENCE", "GOAL_PRESS_N", "GOAL_SHARE", "PegPoseSense", "Posterior", "pose_sense"]
