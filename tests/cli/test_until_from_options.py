"""``run --until`` and ``--from`` carry a run's options over: ``--until`` the initial state is
refused (nothing to pause before: it crashed on an empty trace, exit 3), the "go on with"
command repeats ``--param`` and ``--out``, and a resume with other ``--param`` overrides
than the snapshot's run says so."""

from __future__ import annotations

import json
import shlex
from pathlib import Path

import pytest

from snapfit.cli import main
from snapfit.run_command import go_on_command

ROOT = Path(__file__).resolve().parents[2]
ESTOP = str(ROOT / "tasks" / "estop_button.task")


def test_until_the_initial_state_is_bad_input(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    """Exit 2 naming the initial state and the state after it, before any folder is made."""
    out = tmp_path / "runs"
    assert main(["run", ESTOP, "--until", "approach", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert ("--until approach: 'approach' is the initial state, where the run starts, so "
            "there is nothing to pause before; name a later state (the first after it: "
            "'fast_z_search')") in err, err
    assert "Traceback" not in err
    assert not out.exists() or not any(out.iterdir())


def test_go_on_command_repeats_the_params_and_the_out_folder() -> None:
    """Quoted for a shell; --out only when it is not the default folder."""
    shot = Path("/tmp/a b/snapshot.json")
    assert go_on_command("t.task", shot, {"level_speed": "1 deg/s"}, "/tmp/o") == (
        "assembly-run run t.task --from '/tmp/a b/snapshot.json' --param "
        "'level_speed=1 deg/s' --out /tmp/o")
    assert go_on_command("t.task", shot, None, "runs") == (
        "assembly-run run t.task --from '/tmp/a b/snapshot.json'")


def test_a_resume_with_other_params_than_the_snapshot_says_so(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The snapshot records its run's --param; the printed command resumes with them
    silently, and leaving them out gives a note naming both (the run goes on with this
    run's values: the file's)."""
    out = tmp_path / "runs"
    assert main(["run", ESTOP, "--until", "slow_z_search", "--param", "level_speed=1 deg/s",
                 "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    command = printed.split("(go on with: ", 1)[1].rsplit(")", 1)[0]
    words = shlex.split(command)
    assert words[:3] == ["assembly-run", "run", ESTOP]
    assert words[5:] == ["--param", "level_speed=1 deg/s", "--out", str(out)]
    shot = words[4]
    assert json.loads(Path(shot).read_text())["params"] == {"level_speed": "1 deg/s"}
    assert main(["run", *words[2:], "--until", "level_on_top"]) == 0
    assert "note: the snapshot's run had" not in capsys.readouterr().err
    assert main(["run", ESTOP, "--from", shot, "--until", "level_on_top", "--out",
                 str(out)]) == 0
    assert ("note: the snapshot's run had --param 'level_speed=1 deg/s', this one has no "
            "--param; resuming in 'slow_z_search' with this run's values"
            ) in capsys.readouterr().err


def test_a_pause_no_exit_leads_to_from_the_snapshot_is_noted(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Resumed in slow_z_search, --until approach (the initial state, which no exit enters
    again) cannot pause: a note says so and the run goes on to its end; a state ahead gets
    no note."""
    out = tmp_path / "runs"
    assert main(["run", ESTOP, "--until", "slow_z_search", "--json", "--out", str(out)]) == 0
    shot = json.loads(capsys.readouterr().out)["snapshot"]
    assert main(["run", ESTOP, "--from", shot, "--until", "approach", "--json",
                 "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert ("note: --until approach: no exit leads from 'slow_z_search', where the snapshot "
            "resumes, to 'approach', so the run will not pause there; it runs to its end"
            ) in captured.err
    assert json.loads(captured.out)["status"] == "succeeded"
    assert main(["run", ESTOP, "--from", shot, "--until", "level_on_top", "--out",
                 str(out)]) == 0
    assert "will not pause" not in capsys.readouterr().err


def test_an_older_snapshot_without_params_gets_no_params_note(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A snapshot from before they were recorded does not say its run had no --param:
    it does not know, so a resume with some gets no note on them."""
    out = tmp_path / "runs"
    assert main(["run", ESTOP, "--until", "slow_z_search", "--json", "--out", str(out)]) == 0
    shot = Path(json.loads(capsys.readouterr().out)["snapshot"])
    data = json.loads(shot.read_text())
    del data["params"]
    old = tmp_path / "old.json"
    old.write_text(json.dumps(data))
    assert main(["run", ESTOP, "--from", str(old), "--param", "level_speed=1 deg/s",
                 "--until", "level_on_top", "--out", str(out)]) == 0
    assert "the snapshot's run had" not in capsys.readouterr().err
