"""Exit codes tell the truth: 2 for what the user can fix, 3 for a failure of the simulator
or of the program, with one line on stderr and the traceback in the file it names."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from sim import MujocoRobot, SimDivergedError
from snapfit import cli
from snapfit.cli import main
from tests.cli.test_cli import ESTOP, ROOT
from tests.interrupt import popen_interruptible
from tests.paths import unwritable_folder


def _traceback_file(err: str) -> Path:
    """The file that the one-line failure message names."""
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err
    return Path(err.split("(traceback in ", 1)[1].split(";", 1)[0])


def test_simulator_failure_exits_3_with_the_traceback_in_the_run_folder(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    """The physics diverging while the arm settles at home (no task file causes that): exit 3,
    'simulator error' on one line, the traceback in error.txt of the run folder."""

    def diverge(self: MujocoRobot, home_q: object) -> None:
        raise SimDivergedError(0.1, "non-finite state or MuJoCo instability warning")

    monkeypatch.setattr(MujocoRobot, "reset", diverge)
    assert main(["run", ESTOP, "--out", str(tmp_path)]) == 3
    err = capsys.readouterr().err
    assert err.startswith("assembly-run: simulator error: ")
    assert "simulation diverged at t = 0.1000 s" in err
    where = _traceback_file(err)
    assert where.name == "error.txt" and where.parent.parent == tmp_path
    text = where.read_text(encoding="utf-8")
    assert "Traceback" in text and "SimDivergedError" in text and "def diverge" not in err


def test_unexpected_error_exits_3_with_the_traceback_in_a_temporary_file(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    """A bug outside any run (here check's summary raising): exit 3, 'internal error', the
    traceback in a new temporary file (there is no run folder)."""

    def broken(*args: object) -> str:
        raise RuntimeError("summary went wrong")

    monkeypatch.setattr("snapfit.cli.check_text", broken)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    assert main(["check", ESTOP]) == 3
    err = capsys.readouterr().err
    assert err.startswith("assembly-run: internal error: summary went wrong")
    where = _traceback_file(err)
    assert where.parent == tmp_path and where.name.startswith("assembly-run-error-")
    assert "RuntimeError: summary went wrong" in where.read_text(encoding="utf-8")


def test_a_scene_parameter_the_simulator_refuses_is_bad_input(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """friction: -1 is the file's mistake: check finds it (exit 2, positioned), so neither run
    nor sweep (whose workers could not send the error back) reaches the simulator with it."""
    text = Path(ESTOP).read_text(encoding="utf-8").replace("    slot: 3", "    friction: -1\n"
                                                           "    slot: 3", 1)
    bad = tmp_path / "friction.yaml"
    bad.write_text(text, encoding="utf-8")
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "friction is a positive number" in err and "[scene.params.friction]" in err
    assert main(["run", str(bad), "--out", str(tmp_path / "runs")]) == 2
    assert not (tmp_path / "runs").exists() or not any((tmp_path / "runs").iterdir())
    capsys.readouterr()
    assert main(["sweep", str(bad), "--seeds", "2", "--workers", "2"]) == 2
    assert "friction is a positive number" in capsys.readouterr().err


def test_a_snapshot_that_does_not_fit_leaves_no_run_folder(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A damaged snapshot is bad input (exit 2) and no empty run folder is left behind."""
    out = tmp_path / "runs"
    assert main(["run", ESTOP, "--until", "push", "--out", str(out)]) == 0
    shot = next(out.glob("*/snapshot.json"))
    shot.write_text(shot.read_text(encoding="utf-8").replace('"q_ref"', '"q_ref_gone"'),
                    encoding="utf-8")
    before = set(out.iterdir())
    capsys.readouterr()
    assert main(["run", ESTOP, "--from", str(shot), "--out", str(out)]) == 2
    assert set(out.iterdir()) == before


def test_an_unwritable_tick_cache_is_a_warning_not_an_error(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    """SNAPFIT_CACHE in a folder nothing can be written to: the run goes on in the VM and
    succeeds (exit 0); stderr says so in one plain warning line."""
    monkeypatch.setenv("SNAPFIT_CACHE", str(unwritable_folder(tmp_path) / "snapfit"))
    assert main(["run", ESTOP, "--out", str(tmp_path / "runs")]) == 0
    err = capsys.readouterr().err
    assert "assembly-run: warning: cannot write the tick cache" in err
    assert "Traceback" not in err and "warnings.warn" not in err


def test_ctrl_c_during_a_run_exits_130_with_no_traceback_and_no_half_folder(
        tmp_path: Path) -> None:
    """SIGINT while the run is under way (its folder made): exit 130, no traceback, one
    line that says the run was interrupted and its folder removed, and nothing left under
    --out that could pass for a finished run."""
    out = tmp_path / "out"
    proc = popen_interruptible([sys.executable, "-m", "snapfit.cli", "run", ESTOP,
                                "--out", str(out)], cwd=ROOT, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not (out.exists() and any(out.iterdir())):
        assert proc.poll() is None, "the run ended before it could be interrupted"
        time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err, err
    folder = str(out / "estop_button-seed0-")
    lines = err.strip().splitlines()
    # One line, as the README says (it was this one, then "assembly-run: interrupted"),
    # with the prefix of every other line the command prints about itself (it had none).
    assert len(lines) == 1, err
    assert lines[0].startswith(f"assembly-run: interrupted: the run of {ESTOP}, seed 0, did "
                               f"not finish; nothing was kept ({folder}"), err
    assert lines[0].endswith(" removed)"), err
    assert not any(out.iterdir())


def test_ctrl_c_in_any_command_exits_130_with_one_line(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    """A KeyboardInterrupt in a command that keeps nothing (here check): exit 130 and
    'assembly-run: interrupted', not a traceback."""

    def interrupted(*_: object, **__: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(cli, "_load", interrupted)
    assert main(["check", ESTOP]) == 130
    assert capsys.readouterr().err == "\nassembly-run: interrupted\n"


def test_sweep_and_prepare_say_they_were_interrupted_as_every_command_does(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    """A KeyboardInterrupt while a sweep's or prepare's runs go on: the one line says what
    was kept, prefixed as every other command's (they printed a bare 'interrupted: ...')."""
    from snapfit.prepare.session import Preparation
    from snapfit.sweep.session import SweepSession
    from tests.prepare.test_elements import PEG_TASK

    def interrupted(*_: object, **__: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(SweepSession, "run", interrupted)
    monkeypatch.setattr(Preparation, "run", interrupted)
    out = tmp_path / "sweeps"
    assert main(["sweep", ESTOP, "--seeds", "2", "--workers", "1", "--out", str(out)]) == 130
    (folder,) = out.iterdir()
    assert capsys.readouterr().err == (
        f"\nassembly-run: interrupted: 0 of 2 runs stored in {folder}; go on with: "
        f"assembly-run sweep --resume {folder}\n")
    assert main(["prepare", str(PEG_TASK), "--per-pair", "1", "--workers", "1", "--out",
                 str(tmp_path / "datasets")]) == 130
    assert capsys.readouterr().err == ("\nassembly-run: interrupted: nothing written (prepare "
                                       "remakes the dataset from its seeds)\n")


def test_a_closed_output_pipe_exits_141_silently() -> None:
    """``assembly-run ... --json | head``: a reader that stops reading made a large output
    an "internal error", exit 3, with a traceback file. Here the pipe has no reader at all,
    so the first write fails every time: nothing is printed, the exit is 128 + SIGPIPE."""
    read_end, write_end = os.pipe()
    os.close(read_end)  # no reader: the child's first write gets EPIPE
    try:
        proc = subprocess.run([sys.executable, "-m", "snapfit.cli", "schema"], cwd=ROOT,
                              stdout=write_end, stderr=subprocess.PIPE, text=True, timeout=120)
    finally:
        os.close(write_end)
    assert proc.returncode == 141, proc.stderr
    assert proc.stderr == ""


def test_a_closed_pipe_during_step_prompts_exits_141_and_keeps_no_folder(
        tmp_path: Path) -> None:
    """``run --step ... | head``: the prompts are written while the run goes on, so the
    closed pipe came up inside the run and was reported as the run's internal error (exit
    3, a traceback file). Now it is 141 as anywhere else, and the cut-off run's folder is
    removed, as an interrupted run's."""
    read_end, write_end = os.pipe()
    os.close(read_end)
    out = tmp_path / "runs"
    try:
        proc = subprocess.run([sys.executable, "-m", "snapfit.cli", "run",
                               str(ROOT / "tasks" / "peg_downward.task"), "--step", "--out",
                               str(out)], cwd=ROOT, stdin=subprocess.DEVNULL,
                              stdout=write_end, stderr=subprocess.PIPE, text=True,
                              timeout=300)
    finally:
        os.close(write_end)
    assert proc.returncode == 141, proc.stderr
    assert "internal error" not in proc.stderr and "Traceback" not in proc.stderr
    assert not out.exists() or not any(out.iterdir())
