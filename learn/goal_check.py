"""Fit the sensed test of the goal (``dsl.goal_check``) to the preparatory trials.

Each trial gives one point, the last sample of every channel (where the element left the
peg, and what it pressed with there), and one label from its ground truth: did it end in
the goal. Logistic regression (scikit-learn) on the standardised points draws the line;
its errors on the trials and in 10-fold cross-validation are kept with it, for the
report. Trials the safety limits stopped are left out: their end is the abort, not the
element's.
"""

from __future__ import annotations

import numpy as np
from sklearn.linear_model import LogisticRegression
from sklearn.model_selection import StratifiedKFold, cross_val_predict

from dsl.goal_check import GoalCheck
from learn.peg_dataset import ABORTED, Trial

FOLDS = 10
REGULARISATION_C = 100.0
"""Inverse L2 strength: weak, the classes are far apart in the standardised end values
(a peg on the floor is millimetres below one on the rim) and the line should sit where
the trials put it, not be pulled toward the origin."""


def end_values(trials: list[Trial], channels: tuple[str, ...]) -> np.ndarray:
    """Trials x channels: each channel's last sample (SI)."""
    return np.array([[float(t.series[c][-1]) for c in channels] for t in trials])


def fit_goal_check(trials: list[Trial], channels: tuple[str, ...],
                   goal: str) -> GoalCheck | None:
    """The rule, or None when the trials do not hold both outcomes (nothing to learn)."""
    used = [t for t in trials if t.next_state != ABORTED
            and all(len(t.series.get(c, ())) for c in channels)]
    y = np.array([t.next_state == goal for t in used])
    if len(used) < 2 * FOLDS or y.all() or not y.any() or min(y.sum(), (~y).sum()) < FOLDS:
        return None
    x = end_values(used, channels)
    center = x.mean(axis=0)
    scale = x.std(axis=0)
    scale = np.where(scale > 0, scale, 1.0)
    z = (x - center) / scale
    fit = LogisticRegression(C=REGULARISATION_C, max_iter=5000).fit(z, y)
    cv = cross_val_predict(LogisticRegression(C=REGULARISATION_C, max_iter=5000), z, y,
                           cv=StratifiedKFold(FOLDS, shuffle=True, random_state=0))
    return GoalCheck(channels=channels, center=tuple(float(v) for v in center),
                     scale=tuple(float(v) for v in scale),
                     weights=tuple(float(v) for v in fit.coef_[0]),
                     intercept=float(fit.intercept_[0]), trials=len(used),
                     goal_trials=int(y.sum()), errors=int((fit.predict(z) != y).sum()),
                     cv_errors=int((cv != y).sum()))


__all__ = ["fit_goal_check"]
