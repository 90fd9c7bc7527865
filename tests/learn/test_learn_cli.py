"""``assembly-run learn snap`` on a real 3-seed sweep with --traces: the simulator's snap time
is in the summaries on the trace's clock, the model is written, evaluated, plotted; bad input
exits 2."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest

from snapfit.cli import main
from tests.no_hang import spoiled_trace, within
from tests.sweep.helpers import ESTOP_TASK, only_folder


@pytest.fixture(scope="module")
def traced_sweep(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("traced")
    code = main(["sweep", str(ESTOP_TASK), "--seeds", "3", "--workers", "2", "--traces",
                 "--out", str(out)])
    assert code == 0
    return only_folder(out)


def test_the_truth_records_when_the_latch_snapped(traced_sweep: Path) -> None:
    for seed in range(3):
        s = json.loads((traced_sweep / "runs" / str(seed) / "summary.json").read_text())
        t = s["sim_truth"]["snap_time_s"]
        assert s["sim_truth"]["snapped"] and t is not None
        # On the runtime's clock (not MuJoCo's, which also counts the reset's settling): the
        # push's threshold detector sees the snap's force drop within a few ticks of it.
        push_end = next(x["t_end_s"] for x in s["states"] if x["name"] == "push")
        assert 0.0 <= push_end - t < 0.01


def test_learn_evaluate_and_plot(traced_sweep: Path, tmp_path: Path,
                                 capsys: pytest.CaptureFixture[str]) -> None:
    model = tmp_path / "snap.json"
    assert main(["learn", "snap", "--from", str(traced_sweep), "--out", str(model)]) == 0
    data = json.loads(model.read_text())
    assert data["version"] == 1 and len(data["mu"]) == 18 and data["provenance"]["snaps"] == 3
    # the task it was learned on: the name and the text the sweep ran (its sweep.json)
    text = json.loads((traced_sweep / "sweep.json").read_text())["source"]
    assert text == ESTOP_TASK.read_text(encoding="utf-8")
    assert data["provenance"]["task"] == "estop_button"
    assert data["provenance"]["task_sha256"] == hashlib.sha256(text.encode()).hexdigest()
    # 3 snaps for 18 numbers: the model is written, and the command says it is a guess.
    assert ("note: mu and sigma (18 numbers) are fitted from 3 snaps: too few to trust (the "
            "shipped model is fitted on 40 snaps)" in capsys.readouterr().err)
    png = tmp_path / "stat.png"
    assert main(["learn", "snap", "--evaluate", str(model), "--from", str(traced_sweep),
                 "--json", "--plot", str(png)]) == 0
    figures = json.loads(capsys.readouterr().out)
    for key in ("detection_rate", "false_alarms", "pushing_minutes", "latency_ms_median"):
        assert key in figures
    assert figures["runs"] == 3 and figures["pushing_minutes"] > 0
    assert png.stat().st_size > 1000
    # nothing is overwritten
    assert main(["learn", "snap", "--from", str(traced_sweep), "--out", str(model)]) == 2
    # an output with no folder to go in is refused before the fit, not after it (exit 2)
    capsys.readouterr()
    nowhere = tmp_path / "no_folder" / "snap.json"
    assert main(["learn", "snap", "--from", str(traced_sweep), "--out", str(nowhere)]) == 2
    assert f"no folder {nowhere.parent}" in capsys.readouterr().err
    assert main(["learn", "snap", "--evaluate", str(model), "--from", str(traced_sweep),
                 "--plot", str(nowhere.with_suffix(".png"))]) == 2


def test_bad_input_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["learn", "snap", "--from", str(tmp_path), "--out", str(tmp_path / "m.json")]) == 2
    assert "not a sweep folder" in capsys.readouterr().err
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "snapfit-snap-model", "version": 0}))
    (tmp_path / "runs").mkdir()  # a folder that looks like a sweep: the model is read
    assert main(["learn", "snap", "--evaluate", str(bad), "--from", str(tmp_path)]) == 2
    assert "version 0" in capsys.readouterr().err


def test_a_damaged_run_file_is_named_and_exits_2(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    """A run's summary.json that is not JSON: the message named the run folder and 'a
    summary or trace.json', not the file; now the file, exit 2, no model written."""
    from tests.learn.synthetic import synthetic_run, write_run

    for s in range(3):
        write_run(tmp_path, synthetic_run(s, 0.4 + 0.05 * s))
    summary = tmp_path / "runs" / "2" / "summary.json"
    summary.write_text("{nope")
    out = tmp_path / "m.json"
    assert main(["learn", "snap", "--from", str(tmp_path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"assembly-run: error: {summary}: not JSON (Expecting property name")
    assert "Traceback" not in err and not out.exists()


@pytest.mark.parametrize("kind", ["pipe", "too large"])
def test_a_trace_csv_that_is_a_pipe_or_too_large_is_exit_2_naming_it(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch,
        kind: str) -> None:
    """A run's trace.csv was opened as it was: a FIFO blocked learn snap for ever, and a
    file of any size was read. Now it is refused as a JSON file is (dsl.trace_csv), in its
    words: exit 2 naming the file, no model written."""
    from tests.learn.synthetic import synthetic_run, write_run

    for s in range(3):
        write_run(tmp_path, synthetic_run(s, 0.4 + 0.05 * s))
    trace = tmp_path / "runs" / "0" / "trace.csv"  # the first read (all are of one size)
    says = spoiled_trace(trace, kind, monkeypatch)
    out = tmp_path / "m.json"
    with within(20):
        assert main(["learn", "snap", "--from", str(tmp_path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err == f"assembly-run: error: {trace}: {says}\n"
    assert not out.exists()
