"""A sweep of a task whose model files are missing or unfit: refused before its folder.

The models are read as a run sets up; a sweep compiled the task before it made its folder
but read no model, so a missing snap model was refused by the first run, after the folder
was made and the progress bar had started, and an empty ``TASK-sweep-*`` was left.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

import snapfit.sweep.session as session_module
from snapfit.cli import main
from snapfit.sweep.job import SweepJob, compiled_task
from solver.compile import CompiledTask
from tests.paths import TASK_MODELS, TASKS
from tests.sweep.helpers import ESTOP_TASK


def _missing_snap_model(folder: Path) -> Path:
    text = ESTOP_TASK.read_text(encoding="utf-8")
    assert text.count('model="models/snap.json"') == 1
    path = folder / "t.task"
    path.write_text(text.replace("models/snap.json", "models/nope.json"), encoding="utf-8")
    return path


def _unfit_approach_model(folder: Path) -> Path:
    (folder / "models").mkdir()
    (folder / "models" / "snap.json").write_bytes((TASK_MODELS / "snap.json").read_bytes())
    (folder / "models" / "approach.json").write_text('{"format": "x"}\n', encoding="utf-8")
    path = folder / "f.task"
    path.write_bytes((TASKS / "estop_button_fast.task").read_bytes())
    return path


@pytest.mark.parametrize(("make", "message"), [
    (_missing_snap_model, "error: snap model 'models/nope.json': cannot read the snap model"),
    (_unfit_approach_model, "error: approach model 'models/approach.json': not an approach "
                            "model"),
])
def test_a_model_error_is_refused_before_the_folder_is_made(
        make: Callable[[Path], Path], message: str, tmp_path: Path,
        capsys: pytest.CaptureFixture[str]) -> None:
    """Exit 2 with the positioned error, no progress bar, no --out folder."""
    task = make(tmp_path)
    out = tmp_path / "out"
    code = main(["sweep", str(task), "--seeds", "2", "--workers", "2", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2, err
    assert f"{task}:" in err and message in err, err
    assert "sweep:" not in err and "Traceback" not in err, err  # no bar was started
    assert not out.exists()


def test_a_refusal_by_the_first_run_removes_the_folder_it_made(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    """What the checks before the folder do not foresee (here: the model check skipped) is
    refused by the first run: still exit 2, and the folder this sweep made, with no run in
    it, is removed; the --out folder, which the user may have had, stays."""

    def compile_only(job: SweepJob) -> CompiledTask:
        return compiled_task(job)

    monkeypatch.setattr(session_module, "checked_compile", compile_only)
    out = tmp_path / "out"
    code = main(["sweep", str(_missing_snap_model(tmp_path)), "--seeds", "2", "--workers",
                 "1", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "cannot read the snap model" in err, err
    assert out.is_dir() and not list(out.iterdir())
