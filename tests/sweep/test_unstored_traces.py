"""A ``--traces`` run is stored when its summary is: its trace files wait in a folder of
their own until then, and a resume removes what a run that was never stored left.

Short sweeps of the shipped task in this process (one worker), each episode 1-2 s.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from snapfit.cli import main
from snapfit.sweep.folder import SweepFolder
from tests.sweep.helpers import ESTOP_TASK, only_folder, report_of

RUN_FILES = ["summary.json", "trace.csv", "trace.json"]


def _files(run: Path) -> list[str]:
    return sorted(p.name for p in run.iterdir())


def test_a_run_cut_off_before_its_summary_leaves_no_trace_and_resumes(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    """The sweep stopped between a worker's traces and the summary of seed 1 (here the
    second store interrupted): seed 1's traces are in no file a reader of runs looks at
    (the worker wrote trace.csv and trace.json into runs/1/ before: a trace with no
    summary). Seed 0's summary then removed, as a kill between its traces and its summary
    (or an older snapfit's worker) leaves it: the resume removes those traces, says so,
    and runs both seeds again; every run folder ends with its three files, nothing else."""
    store = SweepFolder.store_run
    calls: list[int] = []

    def cut_off(self: SweepFolder, summary: dict[str, Any], traces: Path | None = None
                ) -> Path:
        calls.append(int(summary["seed"]))
        if len(calls) == 2:
            raise KeyboardInterrupt
        return store(self, summary, traces)

    monkeypatch.setattr(SweepFolder, "store_run", cut_off)
    out = tmp_path / "out"
    assert main(["sweep", str(ESTOP_TASK), "--seeds", "2", "--workers", "1", "--traces",
                 "--out", str(out)]) == 130
    monkeypatch.undo()
    folder = only_folder(out)
    assert _files(folder / "runs" / "0") == RUN_FILES
    (unstored,) = (folder / "runs" / "1").iterdir()
    assert unstored.name.startswith(".unstored-")
    assert sorted(p.name for p in unstored.iterdir()) == ["trace.csv", "trace.json"]
    (folder / "runs" / "0" / "summary.json").unlink()
    capsys.readouterr()

    assert main(["sweep", "--resume", str(folder), "--workers", "1"]) == 0
    err = capsys.readouterr().err
    assert (f"note: {folder / 'runs' / '0'} held trace.csv and trace.json but no "
            "summary.json (the run was cut off before it was stored): removed; seed 0 runs "
            "again") in err, err
    assert "seed 1 runs again" not in err  # its traces were never a run's
    report = report_of(folder)
    assert report["runs"] == 2 and report["runs_this_invocation"] == 2
    assert [_files(folder / "runs" / str(s)) for s in (0, 1)] == [RUN_FILES, RUN_FILES]
