"""Developing one step at a time: --until saves a snapshot, --from resumes, --step pauses."""

from __future__ import annotations

import io
import itertools
import json
import os
from pathlib import Path

import pytest

from runtime.trace import StateVisit
from snapfit.cli import main
from snapfit.run_command import step_prompt
from tests.no_hang import within

ROOT = Path(__file__).resolve().parents[2]
ESTOP = str(ROOT / "tasks" / "estop_button.yaml")


def _run_json(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, dict]:  # type: ignore[type-arg]
    code = main(["run", ESTOP, "--json", *args])
    return code, json.loads(capsys.readouterr().out)


def test_until_then_from_finishes_the_task(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    """--until x_search ends with x_search and a snapshot; --from it runs on to success."""
    code, s = _run_json(capsys, "--until", "x_search", "--out", str(tmp_path))
    assert code == 0 and s["status"] == "paused"
    assert s["states"][-1]["name"] == "x_search"
    snapshot = Path(s["snapshot"])
    assert json.loads(snapshot.read_text())["format"] == "snapfit-snapshot"
    code, r = _run_json(capsys, "--from", str(snapshot), "--out", str(tmp_path))
    assert code == 0 and r["success"]
    names = [v["name"] for v in r["states"]]
    assert names[: len(s["states"]) - 1] == [v["name"] for v in s["states"][:-1]]
    assert names[len(s["states"]) - 1] == "x_search"
    assert r["sim_truth"]["seated"] and r["sim_truth"]["snapped"]
    # --until the state the snapshot resumes in could never pause (a pause is taken on
    # entering a state): refused, where it once ran to the end without a word.
    assert main(["run", ESTOP, "--from", str(snapshot), "--until", "x_search", "--out",
                 str(tmp_path)]) == 2
    assert "resumes in 'x_search' itself" in capsys.readouterr().err
    # The resumed run's trace (and so its plot) is the whole run: the paused run's rows,
    # then its own, one row per tick from t = 0 (the tick both recorded kept once).
    before = json.loads((snapshot.parent / "trace.json").read_text())["rows"]
    meta = json.loads((Path(r["out_dir"]) / "trace.json").read_text())
    assert meta["rows_before_resume"] == before - 1
    with (Path(r["out_dir"]) / "trace.csv").open() as fh:
        times = [float(row.split(",", 1)[0]) for row in list(fh)[1:]]
    assert times[0] == 0.0 and len(times) == meta["rows"]
    assert all(0.0005 < b - a < 0.0015 for a, b in itertools.pairwise(times))


def test_a_resumed_run_goes_on_as_the_run_that_was_not_paused(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--until y_search, then --from: every visit starts and ends at the tick it does in one
    run without the pause. The pause commands the motion its tick computed before the
    snapshot is taken (a snapshot of the stopped arm made y_search 54 ms slower)."""
    code, whole = _run_json(capsys, "--out", str(tmp_path))
    assert code == 0
    code, s = _run_json(capsys, "--until", "y_search", "--out", str(tmp_path))
    code, r = _run_json(capsys, "--from", s["snapshot"], "--out", str(tmp_path))
    assert code == 0
    assert [(v["name"], v["t_start_s"], v["t_end_s"]) for v in r["states"]] == [
        (v["name"], v["t_start_s"], v["t_end_s"]) for v in whole["states"]]
    assert r["cycle_time_s"] == whole["cycle_time_s"]
    # Paused after the snap, the snap clock's history goes with the snapshot: the resumed
    # run's truth is snapped, at the same time as the run that was not paused.
    code, s = _run_json(capsys, "--until", "lift", "--out", str(tmp_path))
    code, r = _run_json(capsys, "--from", s["snapshot"], "--out", str(tmp_path))
    assert r["sim_truth"]["snapped"] and r["success"]
    assert r["sim_truth"]["snap_time_s"] == whole["sim_truth"]["snap_time_s"] is not None
    # The true peaks go with the snapshot as the runtime's own do: the resumed run's truth
    # is the whole run's, not only the part after the pause.
    for key in ("peak_contact_force_n", "peak_point_contact_force_n"):
        assert r["sim_truth"][key] == whole["sim_truth"][key]
    assert r["peak_raw_force_n"] == whole["peak_raw_force_n"]


def test_until_unknown_state_is_bad_input(tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    """An --until state the task lacks: exit 2 with a did-you-mean, nothing run."""
    assert main(["run", ESTOP, "--until", "x_serch", "--out", str(tmp_path)]) == 2
    assert "did you mean 'x_search'" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())
    # A final state ends the run with no snapshot: no state to pause in.
    assert main(["run", ESTOP, "--until", "done", "--out", str(tmp_path)]) == 2
    assert "'done' is a final state" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())


def test_from_a_file_that_is_not_a_snapshot(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    """--from a JSON file of another kind: exit 2, says it is not a snapshot."""
    other = tmp_path / "x.json"
    other.write_text('{"hello": 1}')
    assert main(["run", ESTOP, "--from", str(other), "--out", str(tmp_path)]) == 2
    assert "not a snapfit snapshot" in capsys.readouterr().err


def test_step_prompt_goes_on_and_stops() -> None:
    """The --step prompt shows the transition; Enter goes on, q stops."""
    out = io.StringIO()
    visit = StateVisit("y_search", 1.0, 2.5, "Fy < -3 N")
    assert step_prompt(io.StringIO("\n"), out)(visit, "x_search") is True
    assert "y_search -> x_search" in out.getvalue() and "Fy < -3 N" in out.getvalue()
    assert step_prompt(io.StringIO("q\n"), io.StringIO())(visit, "x_search") is False
    # Answers from no terminal are echoed (they ran into the next line), and so is the end.
    out = io.StringIO()
    step_prompt(io.StringIO("q\n"), out)(visit, "x_search")
    assert out.getvalue().endswith("q: stop here > q\n")
    out = io.StringIO()
    assert step_prompt(io.StringIO(""), out)(visit, "x_search") is True
    assert out.getvalue().endswith("> (end of input)\n")


def test_step_quit_pauses_the_run(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                  monkeypatch: pytest.MonkeyPatch) -> None:
    """--step with 'q' at the first transition pauses the run in the second state, and
    saves a snapshot there as --until does (it saved none), with the command that goes on."""
    monkeypatch.setattr("sys.stdin", io.StringIO("q\n"))
    assert main(["run", ESTOP, "--step", "--out", str(tmp_path)]) == 0
    captured = capsys.readouterr()
    assert "approach -> fast_z_search" in captured.out and "PAUSED" in captured.out
    (shot,) = tmp_path.glob("*/snapshot.json")
    assert json.loads(shot.read_text())["state"] == "fast_z_search"
    assert f"(go on with: assembly-run run {ESTOP} --from {shot} --out {tmp_path})" \
        in captured.out
    # The answers came from no terminal: said once, before the run (it ran through before
    # without a word once its input ended).
    assert "note: --step reads its answers from standard input, which is not a terminal" \
        in captured.err


def test_a_damaged_snapshot_is_bad_input(tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    """A snapshot with fields missing, or a robot state of another model: exit 2, no trace."""
    base = {"format": "snapfit-snapshot", "version": 1, "task": "estop_button",
            "state": "push"}
    missing = tmp_path / "missing.json"
    missing.write_text(json.dumps(base))
    assert main(["run", ESTOP, "--from", str(missing), "--out", str(tmp_path)]) == 2
    assert "is damaged" in capsys.readouterr().err
    wrong = tmp_path / "wrong.json"
    wrong.write_text(json.dumps({**base, "source_sha256": "", "seed": 0, "time_s": 1.0,
                                 "visits": [], "peak_force_n": 0.0, "peak_torque_nm": 0.0,
                                 "robot": {"physics": [1.0, 2.0]}}))
    assert main(["run", ESTOP, "--from", str(wrong), "--out", str(tmp_path / "r")]) == 2
    assert "does not fit this scene" in capsys.readouterr().err


@pytest.mark.parametrize("args", [["run", ESTOP, "--seed", "-1"],
                                  ["sweep", ESTOP, "--seeds", "0"],
                                  ["bench", ESTOP, "--seed", "x"]])
def test_bad_numbers_on_the_command_line_exit_2(args: list[str],
                                                capsys: pytest.CaptureFixture[str]) -> None:
    """A negative seed, zero seeds, a seed that is not a number: argparse's exit 2."""
    with pytest.raises(SystemExit) as e:
        main(args)
    assert e.value.code == 2
    assert "whole number" in capsys.readouterr().err


def test_a_resumed_run_keeps_the_unfiltered_peak_of_before_the_pause(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The snap's raw peak comes before 'lift': paused there and resumed, the summary still
    has it (the snapshot carries the raw peaks like the filtered ones)."""
    code, whole = _run_json(capsys, "--out", str(tmp_path))
    assert code == 0
    code, s = _run_json(capsys, "--until", "lift", "--out", str(tmp_path))
    assert s["peak_raw_force_n"] == whole["peak_raw_force_n"]  # the peak is before lift
    code, r = _run_json(capsys, "--from", s["snapshot"], "--out", str(tmp_path))
    assert code == 0 and r["peak_raw_force_n"] == whole["peak_raw_force_n"]
    assert r["peak_raw_torque_nm"] >= s["peak_raw_torque_nm"] > 0.0


def test_a_resume_with_another_file_says_so_not_that_the_file_changed(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The snapshot names the file it was taken with: resumed with an edited copy elsewhere,
    the note says which file it was taken with (it said the given file had 'changed');
    with the same file edited, it says that file changed."""
    copy = tmp_path / "mine.yaml"
    text = Path(ESTOP).read_text(encoding="utf-8")
    copy.write_text(text, encoding="utf-8")
    (tmp_path / "models").symlink_to(ROOT / "tasks" / "models")
    assert main(["run", str(copy), "--until", "lift", "--json", "--out", str(tmp_path)]) == 0
    snapshot = json.loads(capsys.readouterr().out)["snapshot"]
    assert json.loads(Path(snapshot).read_text())["source_file"] == str(copy.absolute())
    other = tmp_path / "other.yaml"
    other.write_text(text + "# edited\n", encoding="utf-8")
    (tmp_path / "o").mkdir()
    assert main(["run", str(other), "--from", snapshot, "--out", str(tmp_path / "o")]) == 0
    assert (f"note: the snapshot was taken with {copy.absolute()}, not {other}; resuming in "
            f"'lift' with {other}") in capsys.readouterr().err
    copy.write_text(text + "# edited\n", encoding="utf-8")
    assert main(["run", str(copy), "--from", snapshot, "--out", str(tmp_path / "o")]) == 0
    assert f"note: {copy} changed since the snapshot was taken" in capsys.readouterr().err


@pytest.mark.parametrize(("edit", "says"), [
    (lambda d: d.update(estimates=[1]), "is damaged"),
    (lambda d: d["robot"].update(ring_idx=10**9), "ring_idx = 1000000000 is not an "
     "index"),
    (lambda d: d["robot"].update(noise_idx=-10**9), "noise_idx = -1000000000 is "
     "not an index"),
])
def test_a_snapshot_with_a_bad_index_or_table_is_bad_input(
        edit: object, says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """An estimates list was exit 3 at load; a sensor index out of its ring ran on and
    failed later (exit 3, a list index out of range): both are refused at --from."""
    code, s = _run_json(capsys, "--until", "lift", "--out", str(tmp_path))
    assert code == 0
    data = json.loads(Path(s["snapshot"]).read_text())
    edit(data)  # type: ignore[operator]
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    assert main(["run", ESTOP, "--from", str(bad), "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert says in err and "Traceback" not in err


def test_a_resume_beside_a_trace_json_that_cannot_be_read_says_the_start_is_not_shown(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A damaged trace.json beside the snapshot (not JSON, a folder): the resumed run is
    shown from the resume, as before, and exits as before (0), but no longer without a
    word: the note names the file and what is wrong with it."""
    code, s = _run_json(capsys, "--until", "lift", "--out", str(tmp_path))
    assert code == 0
    meta = Path(s["snapshot"]).parent / "trace.json"
    meta.write_text("{", encoding="utf-8")
    code = main(["run", ESTOP, "--json", "--from", s["snapshot"], "--out", str(tmp_path)])
    out, err = capsys.readouterr()
    r = json.loads(out)
    assert code == 0 and r["success"]
    assert (f"note: {meta}: not JSON (Expecting property name enclosed in double quotes: "
            "line 1 column 2 (char 1)), so the run before the snapshot is not shown: the new "
            "trace.csv and states.png start where it resumed, in 'lift'\n") in err
    assert "rows_before_resume" not in json.loads((Path(r["out_dir"]) / "trace.json").read_text())
    meta.unlink()
    meta.mkdir()
    assert main(["run", ESTOP, "--from", s["snapshot"], "--out", str(tmp_path)]) == 0
    assert (f"note: {meta}: a folder, not a trace's metadata, so the run before the snapshot "
            "is not shown") in capsys.readouterr().err


def test_a_resume_beside_a_trace_csv_that_is_a_pipe_says_the_start_is_not_shown(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A FIFO in place of the trace.csv beside the snapshot blocked run --from for ever,
    after the run; now it is refused as every trace.csv is read (dsl.trace_csv), and the
    note names it as it names a trace.json that cannot be read: exit 0, shown from the
    resume."""
    code, s = _run_json(capsys, "--until", "lift", "--out", str(tmp_path))
    assert code == 0
    trace = Path(s["snapshot"]).parent / "trace.csv"
    trace.unlink()
    os.mkfifo(trace)
    with within(300):
        assert main(["run", ESTOP, "--from", s["snapshot"], "--out", str(tmp_path)]) == 0
    assert (f"note: {trace}: not a regular file (a pipe or a device is never read), so the "
            "run before the snapshot is not shown: the new trace.csv and states.png start "
            "where it resumed, in 'lift'\n") in capsys.readouterr().err


def test_step_with_json_keeps_stdout_the_json(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                              monkeypatch: pytest.MonkeyPatch) -> None:
    """--step --json: the prompts go to stderr, so stdout is one JSON document (the prompts
    came before it there)."""
    monkeypatch.setattr("sys.stdin", io.StringIO("\nq\n"))
    assert main(["run", ESTOP, "--step", "--json", "--out", str(tmp_path)]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["status"] == "paused"
    assert "Enter: go on, q: stop here > q" in captured.err
