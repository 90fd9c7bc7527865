"""Golden files: command-line mistakes a new user makes, each answered with what would be
right (tests/golden/cli/usage_mistakes/).

- ``sweep --vary`` of a misspelt uncertainty gets a "did you mean", as ``--param`` does;
- ``run --vary`` says it is ``sweep``'s option, and what fixes an uncertainty for one run;
- ``run --from`` a task file (the arguments swapped) says what ``--from`` takes;
- a ``.task`` text saved under another suffix is read as YAML: the error says that the
  suffix picks the syntax;
- ``run --until`` the initial state says that the run starts there, and names the next;
- ``robot`` given a task file says it is one, and what shows a task's robot;
- YAML's ``{fixed: 8 mm}`` (the ``.task`` syntax's ``fixed``) says how YAML writes it;
- a unit with its ``/`` left out (``mms``) is suggested as the compound unit.

Each exits 2 without a traceback and without running physics. Rewrite with
``pytest --update-golden``.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from snapfit.cli import main
from tests.golden import assert_golden

ROOT = Path(__file__).resolve().parents[2]
TASK = ROOT / "tasks" / "estop_button.task"


def _err(args: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> str:
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return err.replace(str(tmp_path) + "/", "").replace(str(ROOT) + "/", "")


def test_vary_of_a_misspelt_uncertainty_suggests_the_near_one(
        tmp_path: Path, capsys: pytest.CaptureFixture[str],
        request: pytest.FixtureRequest) -> None:
    """--vary box_yw: did you mean 'box_yaw'."""
    err = _err(["sweep", str(TASK), "--seeds", "1", "--vary", "box_yw=uniform(-1 deg, 1 deg)",
                "--out", str(tmp_path / "sweep")], tmp_path, capsys)
    assert_golden("cli/usage_mistakes/vary_misspelt.txt", err, request)


def test_from_a_task_file_says_what_from_takes(
        tmp_path: Path, capsys: pytest.CaptureFixture[str],
        request: pytest.FixtureRequest) -> None:
    """run FILE --from FILE: a task file, not a snapshot; the hint names snapshot.json."""
    err = _err(["run", str(TASK), "--from", str(TASK), "--out", str(tmp_path / "runs")],
               tmp_path, capsys)
    assert_golden("cli/usage_mistakes/from_a_task_file.txt", err, request)


def test_task_text_under_another_suffix_names_the_suffix(
        tmp_path: Path, capsys: pytest.CaptureFixture[str],
        request: pytest.FixtureRequest) -> None:
    """The shipped .task text saved as r.txt: the YAML error says the suffix picks."""
    path = tmp_path / "r.txt"
    path.write_text(TASK.read_text(encoding="utf-8"), encoding="utf-8")
    err = _err(["check", str(path)], tmp_path, capsys)
    assert_golden("cli/usage_mistakes/task_text_as_txt.txt", err, request)


@pytest.mark.parametrize(("args", "golden"), [
    (["run", "FILE", "--sede", "3"], "option_misspelt_run"),
    (["learn", "snap", "--from", "x", "--out", "y.json", "--evalute", "m.json"],
     "option_misspelt_learn_snap"),
    # "did you mean --param?" misled: --param sets no uncertainty; --vary is sweep's.
    (["run", "FILE", "--vary", "z_u=8 mm"], "vary_in_run"),
])
def test_an_unknown_option_gets_its_command_usage_and_the_near_option(
        args: list[str], golden: str, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str], request: pytest.FixtureRequest) -> None:
    """argparse reported an unknown option with the top-level usage and no hint: now the
    command's own usage (a learner's too), and each unknown option with its near one. The
    usage is wrapped at 80 columns whatever the terminal."""
    monkeypatch.setenv("COLUMNS", "80")
    with pytest.raises(SystemExit) as info:
        main([str(TASK) if a == "FILE" else a for a in args])
    assert info.value.code == 2
    err = capsys.readouterr().err.replace(str(ROOT) + "/", "")
    assert "Traceback" not in err
    assert_golden(f"cli/usage_mistakes/{golden}.txt", err, request)


def test_until_the_initial_state_names_the_state_after_it(
        tmp_path: Path, capsys: pytest.CaptureFixture[str],
        request: pytest.FixtureRequest) -> None:
    err = _err(["run", str(TASK), "--until", "approach", "--out", str(tmp_path / "runs")],
               tmp_path, capsys)
    assert_golden("cli/usage_mistakes/until_the_initial_state.txt", err, request)


def test_robot_of_a_task_file_says_it_is_one(
        tmp_path: Path, capsys: pytest.CaptureFixture[str],
        request: pytest.FixtureRequest) -> None:
    err = _err(["robot", str(TASK)], tmp_path, capsys)
    assert_golden("cli/usage_mistakes/robot_of_a_task_file.txt", err, request)


@pytest.mark.parametrize(("name", "old", "new"), [
    ("yaml_fixed_uncertainty", "z_u: {uniform: [-5 mm, 5 mm]}", "z_u: {fixed: 8 mm}"),
    ("unit_without_its_slash", "z: {velocity: -40 mm/s}", "z: {velocity: -40 mms}"),
])
def test_yaml_mistakes_say_what_to_write(
        name: str, old: str, new: str, tmp_path: Path, capsys: pytest.CaptureFixture[str],
        request: pytest.FixtureRequest) -> None:
    text = (ROOT / "tasks" / "estop_button.yaml").read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "t.yaml"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    err = _err(["check", str(path)], tmp_path, capsys)
    assert_golden(f"cli/usage_mistakes/{name}.txt", err, request)
