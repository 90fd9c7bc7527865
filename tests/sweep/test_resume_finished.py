"""``sweep --resume`` of a sweep with nothing left to run: said so, its report kept.

It printed "None episodes/min" and rewrote report.json with ``episodes_per_min: null``,
losing the throughput measured when the seeds ran.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import pytest

from snapfit.cli import main
from tests.sweep.helpers import ESTOP_TASK, lying_task, only_folder, report_of

NOTHING = "nothing to resume: every seed has a summary (2 of 2 in "


@pytest.fixture(scope="module")
def finished(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A finished sweep of seeds 0 and 1 of the shipped task (copy it: it is shared)."""
    out = tmp_path_factory.mktemp("finished")
    assert main(["sweep", str(ESTOP_TASK), "--seeds", "2", "--workers", "2", "--out",
                 str(out)]) == 0
    return only_folder(out)


def _copy(folder: Path, tmp_path: Path) -> Path:
    return Path(shutil.copytree(folder, tmp_path / folder.name))


def _report_bytes(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.glob("report.*"))}


def test_nothing_to_resume_leaves_the_report_as_it_was(
        finished: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Exit 0 (every run succeeded and agrees), the words, and report.md and report.json
    byte for byte as the sweep wrote them, its measured throughput kept."""
    folder = _copy(finished, tmp_path)
    before = _report_bytes(folder)
    assert report_of(folder)["episodes_per_min"] > 0
    capsys.readouterr()
    code = main(["sweep", "--resume", str(folder), "--workers", "1"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert f"{NOTHING}{folder}); report.md and report.json are as they were" in out
    assert "2/2 succeeded" in out
    assert "None" not in out
    assert _report_bytes(folder) == before


def test_a_missing_report_md_is_written_from_report_json(
        finished: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = _copy(finished, tmp_path)
    before = _report_bytes(folder)
    (folder / "report.md").unlink()
    capsys.readouterr()
    assert main(["sweep", "--resume", str(folder), "--workers", "1"]) == 0
    out = capsys.readouterr().out
    assert "report.md was missing: written again from report.json, as it was" in out, out
    assert _report_bytes(folder) == before


def test_a_missing_report_is_written_with_no_made_up_throughput(
        finished: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """No report.json: written from the summaries, with ``episodes_per_min`` null (no run
    was timed), which report.md and the terminal say in words, never as None."""
    folder = _copy(finished, tmp_path)
    (folder / "report.json").unlink()
    capsys.readouterr()
    assert main(["sweep", "--resume", str(folder), "--workers", "1"]) == 0
    out = capsys.readouterr().out
    assert "no run was timed, so they give no throughput" in out, out
    assert "None" not in out
    report = report_of(folder)
    assert report["episodes_per_min"] is None and report["runs"] == 2
    text = (folder / "report.md").read_text(encoding="utf-8")
    assert "no episode ran in the last invocation, so no throughput was measured" in text
    assert "None" not in text


@pytest.mark.parametrize(("edit", "timed"), [
    (lambda r: r.pop("cycle_time_s_median"), True),  # a figure gone: report.md failed
    (lambda r: r.pop("state_exits"), True),  # a report of before state_exits
    (lambda r: r.update(success="all"), True),  # a figure not the summaries'
    (lambda r: r.update(episodes_per_min="fast"), False),  # a throughput that is no number
    (lambda r: r.update(rows=r["rows"][:1]), False),  # the report of other runs
])
def test_a_report_json_not_the_summaries_is_written_anew(
        finished: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], edit: Any,
        timed: bool) -> None:
    """report.md missing and report.json not the summaries' (an older snapfit's, a hand
    edit): the report is written anew from the summaries, not made from it (an internal
    error), keeping the throughput measured when its runs ran if its rows are theirs and
    its throughput numbers; else with none (no run was timed), never one made up."""
    folder = _copy(finished, tmp_path)
    measured = report_of(folder)["episodes_per_min"]
    (folder / "report.md").unlink()
    report = report_of(folder)
    edit(report)
    (folder / "report.json").write_text(json.dumps(report), encoding="utf-8")
    capsys.readouterr()
    assert main(["sweep", "--resume", str(folder), "--workers", "1"]) == 0
    out = capsys.readouterr().out
    again = report_of(folder)
    assert again["success"] == 2 and again["cycle_time_s_median"] > 0
    assert "state_exits" in again and len(again["rows"]) == 2
    assert again["episodes_per_min"] == (measured if timed else None)
    assert ("no run was timed, so they give no throughput" in out) is not timed, out
    assert ("with the throughput measured when they ran" in out) is timed, out
    assert "None" not in out
    assert (folder / "report.md").is_file()


def test_nothing_to_resume_of_a_disagreeing_sweep_exits_1(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The exit code of a finished sweep: 1 where a verdict disagrees with the truth."""
    assert main(["sweep", str(lying_task(tmp_path)), "--seeds", "1", "--workers", "1",
                 "--out", str(tmp_path / "out")]) == 1
    folder = only_folder(tmp_path / "out")
    capsys.readouterr()
    assert main(["sweep", "--resume", str(folder), "--workers", "1"]) == 1
    out = capsys.readouterr().out
    assert "nothing to resume" in out and "DISAGREES: seed 0" in out, out
