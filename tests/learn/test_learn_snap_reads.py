"""``learn snap`` reads a sweep folder once: ``sweep.json`` one time, ``runs/`` listed one time.

It read the manifest twice a command (for the model's provenance, or --evaluate's note on
another task, and again for the note on the seeds with no run) and listed ``runs/`` twice
(for the runs, and again for that note). One read now serves all three; the notes are as
they were.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import learn.sweep_manifest as sweep_manifest
from learn.sweep_manifest import MANIFEST, Manifest
from snapfit.cli import main
from tests.learn.synthetic import TASK, TASK_SOURCE, synthetic_run, write_run


def _sweep(folder: Path) -> Path:
    """Three runs of a sweep asked for four seeds (one never ran)."""
    folder.mkdir()
    manifest = Manifest(task=TASK, file=f"{TASK}.task", source=TASK_SOURCE,
                        seeds=(0, 1, 2, 3), vary=(), traces=True)
    (folder / MANIFEST).write_text(json.dumps(manifest.to_json()))
    for s in range(3):
        write_run(folder, synthetic_run(s, 0.4 + 0.05 * s))
    return folder


def _counted(monkeypatch: pytest.MonkeyPatch) -> dict[str, int]:
    """Counts of the reads of sweep.json (by its one reader) and the listings of runs/."""
    counts = {"sweep.json": 0, "runs/": 0}
    read_json_file, iterdir = sweep_manifest.read_json_file, Path.iterdir

    def read(path: Path, *args: object, **kwargs: object) -> object:
        counts["sweep.json"] += Path(path).name == MANIFEST
        return read_json_file(path, *args, **kwargs)  # type: ignore[arg-type]

    def listing(self: Path) -> object:
        counts["runs/"] += self.name == "runs"
        return iterdir(self)

    monkeypatch.setattr(sweep_manifest, "read_json_file", read)
    monkeypatch.setattr(Path, "iterdir", listing)
    return counts


def test_fitting_and_evaluating_read_the_sweep_once(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    sweep = _sweep(tmp_path / "sweep")
    model = tmp_path / "snap.json"
    counts = _counted(monkeypatch)
    assert main(["learn", "snap", "--from", str(sweep), "--out", str(model)]) == 0
    assert counts == {"sweep.json": 1, "runs/": 1}
    err = capsys.readouterr().err
    assert "note: 1 of the sweep's 4 seeds have no run under runs/" in err
    assert json.loads(model.read_text())["provenance"]["task"] == TASK
    # learned on another task: --evaluate's two notes from the one read
    data = json.loads(model.read_text())
    data["provenance"]["task"] = "other"
    model.write_text(json.dumps(data))
    counts.update({"sweep.json": 0, "runs/": 0})
    assert main(["learn", "snap", "--evaluate", str(model), "--from", str(sweep),
                 "--states", "push"]) == 0
    assert counts == {"sweep.json": 1, "runs/": 1}
    err = capsys.readouterr().err
    assert f"note: the model was learned on the task 'other', the sweep ran '{TASK}'" in err
    assert "the figures are of the other 3 runs" in err
