"""The sensed goal test learned from trials (learn.goal_check, dsl.goal_check)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import dsl.observation_model as om
from dsl.goal_check import GoalCheck
from learn.goal_check import fit_goal_check
from learn.peg_dataset import read_dataset
from tests.learn.synthetic_peg import write_dataset


def test_the_fitted_test_tells_the_goal_from_the_rest(fitted: om.ObservationModel) -> None:
    """The synthetic world's insertions end at Fz -1 N, everything else at -5 or -10 N:
    the learned rule makes no error on its trials nor in cross-validation, and says in for
    a fresh series ending like an insertion, out for one ending on the rim."""
    check = fitted.goal_check
    assert check is not None and check.errors == 0 and check.cv_errors == 0
    assert check.goal_trials == 4 * 8  # Downward from S4, S12, S7, S8, 8 trials each
    ending = {"Fy": 0.0, "Fz": -1.0, "Mtheta": 0.0}
    assert check.inside({c: np.full(5, v) for c, v in ending.items()})
    assert not check.inside({c: np.full(5, v) for c, v in
                             {"Fy": 4.0, "Fz": -5.0, "Mtheta": 0.2}.items()})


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
    check = GoalCheck(channels=("z",), center=(0.0,), scale=(1.0,), weights=(-1.0,),
                      intercept=0.0, trials=0, goal_trials=0, errors=0, cv_errors=0)
    assert check.inside({"z": np.array([0.0, -0.01])})
    assert not check.inside({"Fz": np.array([1.0])})
    assert not check.inside({"z": np.array([])})
    with pytest.raises(ValueError, match="one per channel"):
        GoalCheck(channels=("z",), center=(0.0, 1.0), scale=(1.0,), weights=(1.0,),
                  intercept=0.0, trials=0, goal_trials=0, errors=0, cv_errors=0)
