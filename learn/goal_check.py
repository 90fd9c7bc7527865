"""Fit the sensed test of the goal (``dsl.goal_check``) to the preparatory trials.

Each trial gives one point, the last sample of every channel (where the element left the
peg, and what it pressed with there) and its magnitude, and one label from its ground
truth: did it end in the goal. Logistic regression (scikit-learn) on the standardised
points draws the line;
its errors on the trials and in 10-fold cross-validation are kept with it, for the
report. Trials the safety limits stopped are left out: their end is the abort, not the
element's.
"""

from __future__ import annotations

import numpy as np

from dsl.goal_check import ENVELOPE_SLACK, GoalCheck, Term
from learn.peg_dataset import ABORTED, Trial

FOLDS = 10
BOUNDED_CHANNELS = ("z",)
"""The channels whose (signed) end value must lie within the goal trials' range
(``dsl.goal_check.Term.bounded``): the height, bounded by the slot's floor. The first
test bounded every term, and on the first pass's recipe trials that was too narrow: in
that tree's runs it said out for most insertions (1,028 elements run from the goal)."""
LEFT_OUT_CHANNELS = ("y",)
"""Channels the rule does not use: where the slot lies along y is the part's uncertainty
(2 mm either way), so the peg's side position says nothing a line can use, and a line
fitted with it extrapolates (fitted with it, it said in for a peg 15 mm right of the
slot, on the top surface)."""
FALSE_IN_WEIGHT = 20.0
"""The weight of a trial that did not end in the goal, against 1 for one that did: a
false "in" ends a run in a success with the peg out (a verdict against the truth), a
false "out" costs the run another element (a Downward that presses on the floor and is
sensed in). On the shipped trials (docs/peg_tree.md) 1 gave 12 false ins and 7 false
outs, 20 gave 1 and 46, 100 gave 0 and 68 (many of them Downward pressing on the floor
of a part 0.5 mm high, which the tree then keeps pressing on)."""
REGULARISATION_C = 100.0
"""Inverse L2 strength: weak, the classes are far apart in the standardised end values
(a peg on the floor is millimetres below one on the rim) and the line should sit where
the trials put it, not be pulled toward the origin."""


def end_values(trials: list[Trial], channels: tuple[str, ...]) -> np.ndarray:
    """Trials x (channels, then their magnitudes): each channel's last sample (SI)."""
    x = np.array([[float(t.series[c][-1]) for c in channels] for t in trials])
    return np.hstack([x, np.abs(x)])


def fit_goal_check(trials: list[Trial], channels: tuple[str, ...],
                   goal: str) -> GoalCheck | None:
    """The rule, or None when the trials do not hold both outcomes (nothing to learn)."""
    # scikit-learn costs ~1.5 s to import; only learning fits, so every other command
    # (check's 1 s budget among them) starts without it, as learn.observation's clustering.
    from sklearn.linear_model import LogisticRegression
    from sklearn.model_selection import StratifiedKFold, cross_val_predict

    channels = tuple(c for c in channels if c not in LEFT_OUT_CHANNELS)
    used = [t for t in trials if t.next_state != ABORTED
            and all(len(t.series.get(c, ())) for c in channels)]
    y = np.array([t.next_state == goal for t in used])
    if len(used) < 2 * FOLDS or min(int(y.sum()), int((~y).sum())) < FOLDS:
        return None
    x = end_values(used, channels)
    center = x.mean(axis=0)
    scale = x.std(axis=0)
    scale = np.where(scale > 0, scale, 1.0)
    z = (x - center) / scale
    def regression() -> LogisticRegression:
        return LogisticRegression(C=REGULARISATION_C, max_iter=5000,
                                  class_weight={True: 1.0, False: FALSE_IN_WEIGHT})

    fit = regression().fit(z, y)
    cv = cross_val_predict(regression(), z, y,
                           cv=StratifiedKFold(FOLDS, shuffle=True, random_state=0))
    n = len(channels)
    low, high = x[y].min(axis=0), x[y].max(axis=0)
    bounded = np.array([k < n and channels[k] in BOUNDED_CHANNELS for k in range(2 * n)])
    terms = tuple(Term(channel=channels[k % n], magnitude=k >= n, center=float(center[k]),
                       scale=float(scale[k]), weight=float(fit.coef_[0][k]),
                       goal_low=float(low[k]), goal_high=float(high[k]),
                       bounded=bool(bounded[k]))
                  for k in range(2 * n))
    slack = ENVELOPE_SLACK * (high - low)
    inside = np.all(((x >= low - slack) & (x <= high + slack)) | ~bounded, axis=1)
    said = fit.predict(z) & inside
    cv = cv & inside
    return GoalCheck(terms=terms, intercept=float(fit.intercept_[0]), trials=len(used),
                     goal_trials=int(y.sum()), false_in=int((said & ~y).sum()),
                     false_out=int((~said & y).sum()), cv_false_in=int((cv & ~y).sum()),
                     cv_false_out=int((~cv & y).sum()))


__all__ = ["end_values", "fit_goal_check"]
