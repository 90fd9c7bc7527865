"""The sensed test of the goal: is the peg in, from what the robot measured?

The tree's verdict must say what the ground truth says, and the runtime never sees the
truth. A tree's success leaf is reached by a chain of labels, and one wrong label (a
Downward stopped on the rim classified as stopped on the floor) ends a run at success
with the peg out. So the verdict is not the leaf's but this test's: after every element,
the last sample of each channel (the tick the element stopped on: the peg's measured
height ``z`` and tilt ``theta`` and the forces along the outputs, SI), and its magnitude, go
through a linear rule learned from the preparatory trials (``learn.goal_check``: logistic
regression on the standardised end values, the label "the trial ended in the goal" from
the trials' ground truth). The runtime ends the run in success when it says in, and never at a
success leaf when it says out (docs/peg_tree.md).

Stored in the observation model (``ObservationModel.goal_check``), as data: its terms
(channel, signed or magnitude, standardisation, weight) and the intercept.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Annotated

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

Real = Annotated[float, Field(strict=True)]
"""A number of a learned model file: an integer or a float, not a boolean (pydantic's lax
float takes ``true`` as 1.0). That it is finite is the file reader's check
(``dsl.json_files.non_finite``)."""
Count = Annotated[int, Field(strict=True, ge=0)]
"""A count of a learned model file: an integer >= 0, not ``true`` nor ``3.0``."""

ENVELOPE_SLACK = 0.1
"""How far outside the goal trials' range of a term (as a share of the range's width) a
value may lie and still be judged by the line. A line fitted where the trials are says
nothing of where they are not: a peg that had slid off the part's end and dropped 7 mm
lay deeper than any inserted trial, and the line said in."""


class Term(BaseModel):
    """One input of the rule: the last sample of ``channel`` (SI), or its magnitude
    (``magnitude``: the geometry is mirror-symmetric, so a side force or a tilt says the
    same whichever side it is on), standardised by ``center`` and ``scale``, times
    ``weight``."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    channel: str
    magnitude: bool = False
    center: Real
    scale: Annotated[float, Field(strict=True, gt=0)]
    weight: Real
    goal_low: Real
    goal_high: Real
    """The range of the value over the trials that ended in the goal."""
    bounded: bool = False
    """The rule is trusted only within that range (widened by :data:`ENVELOPE_SLACK` of
    its width): for the height alone, which the slot's floor bounds for a peg that is in
    (the forces and the tilt of a peg in range wider in a tree's runs than in the trials
    a first test is fitted to)."""

    def value(self, x: float) -> float:
        return abs(x) if self.magnitude else x

    def within(self, v: float) -> bool:
        if not self.bounded:
            return True
        slack = ENVELOPE_SLACK * (self.goal_high - self.goal_low)
        return self.goal_low - slack <= v <= self.goal_high + slack

    @property
    def name(self) -> str:
        return f"|end({self.channel})|" if self.magnitude else f"end({self.channel})"


class GoalCheck(BaseModel):
    """``inside`` when ``sum_i w_i (x_i - c_i) / s_i + b > 0`` over its :class:`Term`\\ s,
    ``x_i`` a channel's last sample or its magnitude; with the fit's figures on its own
    trials."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    terms: tuple[Term, ...] = Field(min_length=1)
    intercept: Real
    trials: Count
    """The trials it was fitted on (those the safety limits stopped are left out)."""
    goal_trials: Count
    """Of them, the ones that ended in the goal."""
    false_in: Count
    """Its wrong answers on those trials: said in, not in the goal..."""
    false_out: Count
    """... and said out, in the goal."""
    cv_false_in: Count
    """The same in 10-fold cross-validation (each trial judged by the rule fitted without
    its fold)."""
    cv_false_out: Count

    @property
    def channels(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(t.channel for t in self.terms))

    def score(self, series: Mapping[str, np.ndarray]) -> float | None:
        """The rule's value on an element's series (> 0: in), or None when a channel is
        missing or empty (nothing to judge by)."""
        values = self._values(series)
        return None if values is None else self._score(values)

    def _score(self, values: list[float]) -> float:
        return self.intercept + sum(t.weight * (v - t.center) / t.scale
                                    for t, v in zip(self.terms, values, strict=True))

    def _values(self, series: Mapping[str, np.ndarray]) -> list[float] | None:
        out = []
        for t in self.terms:
            x = series.get(t.channel)
            if x is None or len(x) == 0 or not np.isfinite(x[-1]):
                return None
            out.append(t.value(float(x[-1])))
        return out

    def inside(self, series: Mapping[str, np.ndarray]) -> bool:
        """The goal is sensed: the rule says in, and every bounded term's value lies where
        the goal trials' did (:data:`ENVELOPE_SLACK`)."""
        values = self._values(series)
        return (values is not None and self._score(values) > 0.0
                and all(t.within(v) for t, v in zip(self.terms, values, strict=True)))


__all__ = ["ENVELOPE_SLACK", "Count", "GoalCheck", "Real", "Term"]
