"""The second pass of a preparation: the rows of a run of the shipped tree
(``snapfit.prepare.tree_runs``) are the elements the tree ran, with what it sensed and the
truth around each, checked against the same run's own summary."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest

import dsl
from runtime.run_options import RunOptions
from runtime.tree_sensing import features
from snapfit.cli import main
from snapfit.prepare.tree_runs import INTENDED, TreeRunJob, run_tree
from snapfit.runner import compile_for_scene, run_episode

ROOT = Path(__file__).resolve().parents[2]
PEG_TREE = ROOT / "tasks" / "peg_in_hole.task"


@pytest.mark.parametrize("seed", [3])
def test_a_tree_runs_rows_are_its_elements_with_the_truth_around_each(seed: int) -> None:
    """One seed of the tree: a row per element in the order run, the first from S0, each
    starting where the one before ended (one truth read between them), the last ending
    in the run's final truth; each row's series gives exactly the features the router
    classified (so the model learns from what the tree senses)."""
    rows = run_tree(TreeRunJob(str(PEG_TREE), (seed,)), 0)["rows"]
    report = run_episode(compile_for_scene(dsl.load(PEG_TREE)), seed, RunOptions())
    records = report.result.summary()["tree"]["elements"]
    assert [r["element"] for r in rows] == [r["element"] for r in records]
    assert rows[0]["initial_state"] == "S0" and rows[0]["element"] == "Downward"
    for a, b in itertools.pairwise(rows):
        assert a["next_state"] == b["initial_state"]
    assert rows[-1]["next_state"] == report.sim_truth["contact_state"]
    for row, rec in zip(rows, records, strict=True):
        assert row["intended_state"] == INTENDED and row["seed"] == seed
        got = features({c: np.asarray(v) for c, v in row["series"].items()})
        for name, value in rec["features"].items():
            # The rows keep 4 decimals of a force, 7 of a height [m]: the rounding only.
            assert got[name] == pytest.approx(value, abs=2e-4), name


def test_tree_runs_need_a_tree(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    """--tree-runs on a file without a tree is bad input, exit 2, before any trial."""
    no_tree = ROOT / "tasks" / "peg_elements.task"
    assert main(["prepare", str(no_tree), "--per-pair", "1", "--tree-runs", "2",
                 "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "--tree-runs runs the file's tree" in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())
