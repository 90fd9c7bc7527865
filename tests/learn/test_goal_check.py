"""The sensed goal test learned from trials (learn.goal_check, dsl.goal_check)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import dsl.observation_model as om
from dsl.goal_check import GoalCheck, Term
from learn.goal_check import fit_goal_check
from learn.peg_dataset import read_dataset
from tests.learn.synthetic_peg import trial, write_dataset


def test_the_fitted_test_tells_the_goal_from_the_rest(fitted: om.ObservationModel) -> None:
    """The synthetic world's insertions end at Fz -1 N, everything else at -5 or -10 N:
    the learned rule makes no error on its trials nor in cross-validation, and says in for
    a fresh insertion (Downward from S4), out for a fresh stay on the top (from S1)."""
    check = fitted.goal_check
    assert check is not None and check.false_in == check.false_out == 0
    assert check.cv_false_in == check.cv_false_out == 0
    assert check.goal_trials == 4 * 8  # Downward from S4, S12, S7, S8, 8 trials each
    fresh = [{c: np.asarray(v) for c, v in trial(e, s, 10**6 + k)["series"].items()}
             for k, (e, s) in enumerate([("Downward", "S4"), ("Downward", "S1")])]
    assert check.inside(fresh[0]) and not check.inside(fresh[1])


def test_it_survives_save_and_load(fitted: om.ObservationModel, tmp_path: Path) -> None:
    fitted.save(tmp_path / "m.json")
    assert om.load(tmp_path / "m.json").goal_check == fitted.goal_check


def test_no_test_without_both_outcomes(tmp_path: Path) -> None:
    """Trials that never reach the goal (or only do) teach no line: None."""
    data = read_dataset(write_dataset(tmp_path / "t.jsonl", per_pair=8))
    none_in = [t for t in data.trials if t.next_state != "S18"]
    assert fit_goal_check(none_in, data.channels, "S18") is None


def test_a_missing_channel_is_not_in() -> None:
    """An element whose series lacks a channel of the test (or is empty) is never taken for
    the goal: nothing says it is in."""
    check = GoalCheck(terms=(Term(channel="z", center=0.0, scale=1.0, weight=-1.0,
                                   goal_low=-1.0, goal_high=1.0),),
                      intercept=0.0, trials=0, goal_trials=0, false_in=0, false_out=0,
                      cv_false_in=0, cv_false_out=0)
    assert check.inside({"z": np.array([0.0, -0.01])})
    assert not check.inside({"Fz": np.array([1.0])})
    assert not check.inside({"z": np.array([])})


def test_a_magnitude_term_is_the_same_on_either_side() -> None:
    """A tilt term on the magnitude: 5 deg either way is out, level is in (the wedged peg
    of docs/peg_tree.md, mirrored)."""
    check = GoalCheck(terms=(Term(channel="theta", magnitude=True, center=0.0, scale=0.01,
                                  weight=-1.0, goal_low=0.0, goal_high=1.0),),
                      intercept=5.0, trials=0, goal_trials=0, false_in=0, false_out=0,
                      cv_false_in=0, cv_false_out=0)
    assert check.inside({"theta": np.array([0.0])})
    assert not check.inside({"theta": np.array([0.09])})
    assert not check.inside({"theta": np.array([-0.09])})


def test_outside_the_goal_trials_range_is_not_in() -> None:
    """The line is trusted only where the goal trials lay (ENVELOPE_SLACK of the range
    beyond it): a peg deeper than any insertion (it slid off the part's end and dropped)
    is out, though the line alone says in."""
    check = GoalCheck(terms=(Term(channel="z", center=0.0, scale=0.001, weight=-1.0,
                                  goal_low=-0.0065, goal_high=-0.005, bounded=True),),
                      intercept=0.0, trials=0, goal_trials=0, false_in=0, false_out=0,
                      cv_false_in=0, cv_false_out=0)
    assert check.inside({"z": np.array([-0.006])})
    assert check.inside({"z": np.array([-0.0066])})  # within the slack (0.15 mm)
    score = check.score({"z": np.array([-0.0071])})
    assert score is not None and score > 0 and not check.inside({"z": np.array([-0.0071])})
