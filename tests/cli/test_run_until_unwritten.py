"""run --until NAME where NAME is a transition target not yet written: the run pauses
where the machine would enter it; check (and a run without --until) still say the state
is missing; after writing it, --from the snapshot goes on."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from snapfit.cli import main
from tests.paths import beside_task_models

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = (ROOT / "tasks" / "estop_button.task").read_text(encoding="utf-8")
X_SEARCH = SHIPPED[SHIPPED.index("# 4 x search"):SHIPPED.index("# 5 rotate")]


def _unwritten(tmp_path: Path) -> Path:
    """The shipped task as it is before x_search is written (y_contact goes to it)."""
    path = beside_task_models(tmp_path) / "step.task"  # its snap model beside it
    path.write_text(SHIPPED.replace(X_SEARCH, ""), encoding="utf-8")
    return path


def test_check_still_reports_the_missing_state(tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(_unwritten(tmp_path))]) == 2
    assert "unknown state 'x_search'" in capsys.readouterr().err


def test_until_an_unwritten_state_pauses_there_and_from_goes_on(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Paused on entering x_search (exit 0, a snapshot, a note); with x_search written,
    --from the snapshot runs on to success."""
    path = _unwritten(tmp_path)
    code = main(["run", str(path), "--until", "x_search", "--json", "--out", str(tmp_path)])
    captured = capsys.readouterr()
    summary = json.loads(captured.out)
    assert code == 0 and summary["status"] == "paused"
    assert [v["name"] for v in summary["states"]][-2:] == ["y_contact", "x_search"]
    assert "'x_search' is not written yet" in captured.err
    path.write_text(SHIPPED, encoding="utf-8")  # now write it
    code = main(["run", str(path), "--from", summary["snapshot"], "--json", "--out",
                 str(tmp_path)])
    resumed = json.loads(capsys.readouterr().out)
    assert code == 0 and resumed["success"]


def test_a_run_without_until_refuses_the_missing_state(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", str(_unwritten(tmp_path)), "--out", str(tmp_path / "r")]) == 2
    assert "unknown state 'x_search'" in capsys.readouterr().err
