"""The sensed test of the goal: is the peg in, from what the robot measured?

The tree's verdict must say what the ground truth says, and the runtime never sees the
truth. A tree's success leaf is reached by a chain of labels, and one wrong label (a
Downward stopped on the rim classified as stopped on the floor) ends a run at success
with the peg out. So the verdict is not the leaf's but this test's: after every element,
the last sample of each channel (the tick the element stopped on: the peg's measured
position ``y``, ``z`` and the forces along the outputs, SI) goes through a linear rule
learned from the preparatory trials (``learn.goal_check``: logistic regression on the
standardised end values, the label "the trial ended in the goal" from the trials'
ground truth). The runtime ends the run in success when it says in, and never at a
success leaf when it says out (docs/peg_tree.md).

Stored in the observation model (``ObservationModel.goal_check``), as data: the channels,
their standardisation, the weights and the intercept.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator


class GoalCheck(BaseModel):
    """``inside`` when ``sum_i w_i (x_i - c_i) / s_i + b > 0``, ``x_i`` the last sample of
    ``channels[i]`` (SI); with the fit's figures on its own trials."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    channels: tuple[str, ...] = Field(min_length=1)
    center: tuple[float, ...]
    scale: tuple[float, ...]
    weights: tuple[float, ...]
    intercept: float
    trials: int = Field(ge=0)
    """The trials it was fitted on (those the safety limits stopped are left out)."""
    goal_trials: int = Field(ge=0)
    """Of them, the ones that ended in the goal."""
    errors: int = Field(ge=0)
    """Its wrong answers on those trials."""
    cv_errors: int = Field(ge=0)
    """Its wrong answers in 10-fold cross-validation (each trial judged by the rule fitted
    without its fold)."""

    @model_validator(mode="after")
    def _sizes(self) -> GoalCheck:
        n = len(self.channels)
        if not (len(self.center) == len(self.scale) == len(self.weights) == n):
            raise ValueError(f"center, scale and weights must have {n} values, one per channel")
        if any(not s > 0 or not np.isfinite(s) for s in self.scale):
            raise ValueError("scale must be positive and finite")
        return self

    def score(self, series: Mapping[str, np.ndarray]) -> float | None:
        """The rule's value on an element's series (> 0: in), or None when a channel is
        missing or empty (nothing to judge by)."""
        total = self.intercept
        for ch, c, s, w in zip(self.channels, self.center, self.scale, self.weights,
                               strict=True):
            x = series.get(ch)
            if x is None or len(x) == 0 or not np.isfinite(x[-1]):
                return None
            total += w * (float(x[-1]) - c) / s
        return total

    def inside(self, series: Mapping[str, np.ndarray]) -> bool:
        """The goal is sensed: the rule says in (module docstring)."""
        value = self.score(series)
        return value is not None and value > 0.0


__all__ = ["GoalCheck"]
