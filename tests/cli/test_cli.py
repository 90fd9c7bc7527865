"""The assembly-run CLI: exit codes, outputs that never overwrite, JSON shapes, --help."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from snapfit.cli import build_parser, main
from tests.paths import beside_task_models

ROOT = Path(__file__).resolve().parents[2]
ESTOP = str(ROOT / "tasks" / "estop_button.yaml")
BAD = ROOT / "tests" / "bad_tasks"


def test_check_ok(capsys: pytest.CaptureFixture[str]) -> None:
    """check on the shipped task exits 0 and prints a one-line summary."""
    assert main(["check", ESTOP]) == 0
    assert ": ok: task 'estop_button'" in capsys.readouterr().out


def test_check_json_mirrors_sections(capsys: pytest.CaptureFixture[str]) -> None:
    """check --json prints the model with the file's sections as top-level keys."""
    assert main(["check", ESTOP, "--json"]) == 0
    model = json.loads(capsys.readouterr().out)
    for key in ("robot", "scene", "frames", "chains", "outputs", "states"):
        assert key in model
    assert '"pos":' not in json.dumps(model)


def test_bad_file_exits_2_without_traceback(capsys: pytest.CaptureFixture[str]) -> None:
    """Every file of the bad-input corpus: exit 2, a file:line:col message, no traceback.
    In this process (an exception main() let through would fail the test: the same proof
    as a traceback, at a 40th of the time of a process each), and the first three also as
    the command a user runs, a process of its own."""
    files = sorted(BAD.glob("*.yaml"))
    assert len(files) >= 20
    for f in files:
        code = main(["check", str(f)])
        err = capsys.readouterr().err
        if code == 0:
            continue  # a warning-only file (pinned by the dsl golden tests)
        assert code == 2, (f, err)
        assert "Traceback" not in err, f
        assert ":" in err.splitlines()[0]
    for f in files[:3]:
        proc = subprocess.run([sys.executable, "-m", "snapfit.cli", "check", str(f)],
                              capture_output=True, text=True, cwd=ROOT, check=False)
        assert proc.returncode in (0, 2), (f, proc.stderr)
        assert "Traceback" not in proc.stderr, f


def test_missing_file_is_bad_input(capsys: pytest.CaptureFixture[str]) -> None:
    """A file that does not exist is a task-file error (exit 2), not a crash."""
    assert main(["check", "no/such/task.yaml"]) == 2
    assert "no/such/task.yaml" in capsys.readouterr().err


def test_run_json_and_new_folder_each_time(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    """run --json has the summary keys; a second run makes a second folder, keeping the first."""
    assert main(["run", ESTOP, "--seed", "1", "--out", str(tmp_path), "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    for key in ("success", "states", "cycle_time_s", "peak_force_n", "peak_torque_nm"):
        assert key in s
    assert {"name", "t_start_s", "t_end_s", "exit"} <= set(s["states"][0])
    assert {"seated", "snapped", "z_u_true_m"} <= set(s["sim_truth"])
    first = Path(s["out_dir"])
    marker = first / "keep.txt"
    marker.write_text("mine")
    assert main(["run", ESTOP, "--seed", "1", "--out", str(tmp_path), "--json"]) == 0
    second = Path(json.loads(capsys.readouterr().out)["out_dir"])
    assert second != first and marker.read_text() == "mine"
    for name in ("trace.csv", "trace.json", "summary.json", "states.png"):
        assert (second / name).exists()


def test_failed_task_exits_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A task that runs but cannot succeed (timeout into a failure state) exits 1."""
    text = Path(ESTOP).read_text().replace("timeout: 4 s -> failed", "timeout: 0.05 s -> failed", 1)
    bad = beside_task_models(tmp_path) / "short.yaml"
    bad.write_text(text)
    assert main(["run", str(bad), "--out", str(tmp_path / "runs")]) == 1
    out = capsys.readouterr().out
    assert "FAILED" in out and "timeout" in out


@pytest.mark.parametrize("command", ["check", "run", "bench", "sweep"])
def test_help_on_every_command(command: str) -> None:
    """Every command answers --help (exit 0)."""
    with pytest.raises(SystemExit) as e:
        build_parser().parse_args([command, "--help"])
    assert e.value.code == 0


def test_out_that_is_a_file_is_refused_before_the_run(tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    """--out naming a file: exit 2 with a message, the file untouched, nothing run."""
    target = tmp_path / "notes.txt"
    target.write_text("mine")
    assert main(["run", ESTOP, "--out", str(target)]) == 2
    assert "is a file" in capsys.readouterr().err
    assert target.read_text() == "mine"


@pytest.mark.parametrize("args", [["schema", "-o", "{missing}/schema.json"],
                                  ["fmt", ESTOP, "--to", "task", "-o", "{missing}/x.task"],
                                  ["explain", ESTOP, "--graph", "{missing}/g.png"]])
def test_writing_into_a_missing_folder_is_bad_input(args: list[str], tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    """An output path in a folder that does not exist: exit 2, a plain message."""
    missing = str(tmp_path / "no" / "such")
    assert main([a.format(missing=missing) for a in args]) == 2
    err = capsys.readouterr().err
    assert "No such file or directory" in err and "Traceback" not in err


def test_robot_flange_world_says_what_is_wrong_and_what_would_be_right(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`robot FILE --flange world` said "no site or body named 'world'; ... bodies are
    world, ...": world is a body, MuJoCo's fixed one. Now: exit 2, why it cannot be the
    flange and the candidates, no traceback."""
    from sim.ur5e import ur5e_mjcf

    arm = tmp_path / "arm.xml"
    arm.write_text(ur5e_mjcf())
    assert main(["robot", str(arm), "--flange", "world"]) == 2
    err = capsys.readouterr().err
    assert err == (f"assembly-run: error: {arm}: 'world' is the world body, fixed in space (no "
                   "joint of the arm moves it), so it cannot be the flange; name a site or body "
                   "at the arm's end: candidate bodies are tool; sites are flange, ft_sensor\n")


def test_robot_on_a_task_file_or_a_file_with_no_hinge_says_what_it_is(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """`robot tasks/estop_button.task` gave MuJoCo's "could not find decoder for resource",
    and a file with no hinge joint (a floor plane) "name one with --flange", which cannot
    help: exit 2 with what the file is."""
    assert main(["robot", ESTOP]) == 2
    assert ("a task file, not an arm file: `robot` reads an arm's MJCF (.xml) or URDF file "
            f"(`assembly-run explain {ESTOP}` shows a task's robot)") in capsys.readouterr().err
    plane = tmp_path / "plane.xml"
    plane.write_text('<mujoco><worldbody><geom type="plane" size="1 1 0.1"/>'
                     '<body name="box"><freejoint/><geom type="box" size=".1 .1 .1"/></body>'
                     "</worldbody></mujoco>")
    assert main(["robot", str(plane)]) == 2
    assert ("no hinge joint: snapfit drives an arm by its hinge joints, base to flange, and "
            "this file has none (not an arm?)") in capsys.readouterr().err
