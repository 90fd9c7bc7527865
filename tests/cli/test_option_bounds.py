"""Command-line values past a bound are bad input (exit 2, a message naming the option),
not exit 3 after work: a fixed --vary value out of its range, more seeds than a sweep runs,
a --sample-period that is NaN, infinite or of more than 10,000 control periods, a dataset
header whose sample period is NaN."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from learn.errors import ModelError
from learn.peg_dataset import read_dataset
from snapfit.cli import main
from tests.learn.synthetic_peg import header
from tests.paths import TASKS


@pytest.mark.parametrize(("args", "says"), [
    (["sweep", str(TASKS / "estop_button.task"), "--seeds", "1", "--vary", "z_u=1001 mm"],
     "--vary z_u: 1001 mm is out of range"),
    (["sweep", str(TASKS / "estop_button.task"), "--seeds", "99999999999999999999999"],
     "a sweep runs at most 1,000,000 seeds"),
    (["prepare", str(TASKS / "peg_in_hole.task"), "--per-pair", "1", "--sample-period", "nan"],
     "--sample-period nan ms is not a whole number, from 1 to 10,000, of the robot's "
     "control periods"),
    (["prepare", str(TASKS / "peg_in_hole.task"), "--per-pair", "1", "--sample-period", "inf"],
     "--sample-period inf ms is not a whole number, from 1 to 10,000, of the robot's "
     "control periods"),
    (["prepare", str(TASKS / "peg_in_hole.task"), "--per-pair", "1", "--sample-period", "1e308"],
     "from 1 to 10,000"),
])
def test_a_value_past_its_bound_exits_2(args: list[str], says: str, tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*args, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert says in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_a_dataset_whose_sample_period_is_nan_is_refused(tmp_path: Path) -> None:
    h = header()
    h["sample_period_s"] = float("nan")
    path = tmp_path / "d.jsonl"
    path.write_text(json.dumps(h) + "\n")
    with pytest.raises(ModelError, match="'sample_period_s' must be a finite number > 0"):
        read_dataset(path)
