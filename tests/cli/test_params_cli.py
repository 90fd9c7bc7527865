"""``run`` and ``sweep`` with ``--param NAME=VALUE``: the override reaches the run, and a
parameter the task does not declare, or a value of another unit, exits 2 before any run."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import dsl
from snapfit.cli import main

ROOT = Path(__file__).resolve().parents[2]
ESTOP_TASK = str(ROOT / "tasks" / "estop_button.task")


def test_an_override_changes_the_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Levelling at 1 deg/s instead of 15 deg/s cannot bring theta from 12 deg to level in
    the state's 3 s timeout: the run fails there, which the shipped values never do."""
    code = main(["run", ESTOP_TASK, "--out", str(tmp_path), "--json",
                 "--param", "level_speed=1 deg/s"])
    summary = json.loads(capsys.readouterr().out)
    assert code == 1 and not summary["success"]
    assert summary["params"]["level_speed"] == "1 deg/s"  # the value the run used
    assert summary["params"]["contact_force"] == "3 N"
    last = next(s for s in summary["states"] if s["name"] == "rotate_theta")
    assert last["t_end_s"] - last["t_start_s"] == pytest.approx(3.0, abs=0.002)


@pytest.mark.parametrize(("command", "extra"), [("run", []), ("sweep", ["--seeds", "1"])])
@pytest.mark.parametrize(("param", "message"), [
    ("contact_forse=4 N", "unknown parameter 'contact_forse' (did you mean 'contact_force'?)"),
    ("contact_force=4 mm", "'contact_force' is a force [N], got a length [mm]"),
    ("contact_force", "--param takes NAME=VALUE"),
])
def test_a_bad_override_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                command: str, extra: list[str], param: str,
                                message: str) -> None:
    out = ["--out", str(tmp_path / "runs")] if command == "run" else []
    assert main([command, ESTOP_TASK, *out, *extra, "--param", param]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not (tmp_path / "runs").exists()  # refused before any run


def test_an_override_of_an_unused_parameter_says_it_changes_nothing(tmp_path: Path) -> None:
    """The tutorial's slip: the parameter declared, its value still written as a literal in
    the states. The load's warning for it names the override and says it changes nothing
    (the generic 'is never used' was all a learner saw, and the run went on unchanged)."""
    text = Path(ESTOP_TASK).read_text(encoding="utf-8")
    used = "-level_speed"
    assert used in text
    path = tmp_path / "literal.task"
    path.write_text(text.replace(used, "-15 deg/s"), encoding="utf-8")
    _, warnings = dsl.load_file_with_warnings(path, {"level_speed": "1 deg/s"})
    (w,) = [w for w in warnings if w.key_path == "params.level_speed"]
    assert w.message == ("parameter 'level_speed' is never used, so --param "
                         "level_speed=1 deg/s changes nothing")
    _, plain = dsl.load_file_with_warnings(path)
    (p,) = [w for w in plain if w.key_path == "params.level_speed"]
    assert p.message == "parameter 'level_speed' is never used"
