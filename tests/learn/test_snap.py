"""The snap learner: windows, the chi-square closed form, the fits, the model file, the test."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import chi2

from learn import ModelError, SnapModel, WindowLayout, detection_probability, threshold_for
from learn.snap import evaluate, evaluate_run, fit, fit_covariance, learn_from_sweep, snap_window
from learn.snap_model import default_offset_weights
from tests.learn.synthetic import PERIOD_S, synthetic_run, write_run

LAYOUT = WindowLayout(samples=9, spacing_s=0.002, snap_index=4,
                      offset_weights=default_offset_weights(9, 4))


def test_window_holds_the_samples_around_the_snap_minus_their_weighted_offset() -> None:
    run = synthetic_run(0, snap_time_s=0.5, noise=0.0)
    w = snap_window(run, LAYOUT)
    assert w is not None and w.shape == (18,)
    fz = w[:9]
    # sample 4 is the tick of the snap (the dip's bottom), the samples 2 ms apart
    snap_tick = 500
    raw = run.channels[0, snap_tick - 8:snap_tick + 9:2]
    weights = np.asarray(LAYOUT.offset_weights)
    np.testing.assert_allclose(fz, raw - raw @ weights)
    assert np.argmin(fz) == LAYOUT.snap_index
    assert abs(float(fz @ weights)) < 1e-12  # the offset is gone


def test_window_too_close_to_the_start_is_none() -> None:
    assert snap_window(synthetic_run(0, snap_time_s=0.004), LAYOUT) is None


@pytest.mark.parametrize("n", [2, 4, 18, 30])
@pytest.mark.parametrize("p", [0.5, 0.9, 0.99, 0.999])
def test_closed_form_threshold_matches_chi2_ppf(n: int, p: float) -> None:
    c = threshold_for(p, n)
    assert c * c == pytest.approx(chi2.ppf(p, n), rel=1e-9)
    assert detection_probability(c, n) == pytest.approx(chi2.cdf(c * c, n), abs=1e-12)


def test_closed_form_refuses_odd_windows_and_impossible_probabilities() -> None:
    with pytest.raises(ValueError, match="even"):
        detection_probability(3.0, 17)
    with pytest.raises(ValueError, match="between 0 and 1"):
        threshold_for(1.0, 18)


def test_fit_shapes_diag_band_full() -> None:
    rng = np.random.default_rng(1)
    w = rng.standard_normal((40, 6)) @ rng.standard_normal((6, 6))
    diag, band, full = (fit_covariance(w, k) for k in ("diag", "band", "full"))
    for s in (diag, band, full):
        assert s.shape == (6, 6)
        np.testing.assert_allclose(s, s.T)
        np.linalg.cholesky(s)
    assert np.count_nonzero(diag - np.diag(np.diag(diag))) == 0
    i, j = np.indices((6, 6))
    assert np.all(band[np.abs(i - j) > 1] == 0) and np.any(band[np.abs(i - j) == 1] != 0)
    np.testing.assert_allclose(np.diag(diag), np.diag(full))
    np.testing.assert_allclose(full, np.cov(w, rowvar=False), rtol=1e-5)


def _model(tmp_path: Path) -> SnapModel:
    runs = [synthetic_run(s, 0.5 + 0.01 * s) for s in range(20)]
    windows = np.array([snap_window(r, LAYOUT) for r in runs])
    return fit(windows, LAYOUT, "diag", 0.99, {"seeds": list(range(20))})


def test_json_round_trip_and_version_refusal(tmp_path: Path) -> None:
    model = _model(tmp_path)
    path = tmp_path / "snap.json"
    model.save(path)
    back = SnapModel.load(path)
    np.testing.assert_array_equal(back.mu, model.mu)
    np.testing.assert_array_equal(back.sigma, model.sigma)
    assert back.layout == model.layout and back.c == model.c and back.cov == "diag"
    data = json.loads(path.read_text())
    data["version"] = 99
    with pytest.raises(ModelError, match="version 99"):
        SnapModel.from_json(data)
    data["version"] = 1
    data["mu"] = data["mu"][:-1]
    with pytest.raises(ModelError, match="shape"):
        SnapModel.from_json(data)
    path.write_text("{not json")
    with pytest.raises(ModelError, match="not JSON"):
        SnapModel.load(path)
    # A spacing of Infinity or NaN passed the positive test and failed later (exit 3).
    data = json.loads(json.dumps(model.to_json()))
    for bad, written in ((math.inf, "Infinity"), (math.nan, "NaN")):
        data["window"]["spacing_s"] = bad
        with pytest.raises(ModelError, match=f"window.spacing_s: {written} is not a finite"):
            SnapModel.from_json(data)
    data["window"]["spacing_s"] = 0.0
    with pytest.raises(ModelError, match="the spacing must be positive and finite"):
        SnapModel.from_json(data)


def _edited(model: SnapModel, key: str, value: object) -> dict[str, object]:
    """``model``'s JSON with ``key`` (``mu.0``, ``window.samples``: dotted, list indices as
    numbers) set to ``value``."""
    data = json.loads(json.dumps(model.to_json()))
    *head, last = key.split(".")
    at = data
    for k in head:
        at = at[int(k)] if isinstance(at, list) else at[k]
    if isinstance(at, list):
        at[int(last)] = value
    else:
        at[last] = value
    return data


@pytest.mark.parametrize(("key", "value", "says"), [
    # Each was read as a model that ran: NaN in mu or a weight made the distance NaN, so
    # the snap was never detected (a wrong result, not an error).
    ("mu.3", math.nan, "mu.3: NaN is not a finite number"),
    ("mu.0", -math.inf, "mu.0: -Infinity is not a finite number"),
    ("window.offset_weights.2", math.nan, "window.offset_weights.2: NaN is not a finite"),
    ("window.offset_weights.0", math.inf, "window.offset_weights.0: Infinity is not a"),
    ("sigma.1.1", math.inf, "sigma.1.1: Infinity is not a finite number"),
    ("c", math.nan, "c: NaN is not a finite number"),
    ("c", -1.0, "c: -1; the threshold on the distance must be positive"),
    ("p", math.nan, "p: NaN is not a finite number"),
    ("p", 1.5, "p: 1.5 is not a probability in (0, 1)"),
    ("c_squared", 5.0, "c_squared: 5 is not c squared"),
    # cholesky reads one triangle: an asymmetric sigma passed, and the run inverted it
    ("sigma.0.1", 1e-3, "sigma: not symmetric (sigma.0.1 is 0.001 but sigma.1.0 is 0)"),
    ("sigma.0.0", -1.0, "sigma: not positive definite"),
    # JSON true is Python's True == 1; 9.5 samples were int(9.5) = 9
    ("version", True, "snap model version true is not supported"),
    ("window.samples", True, "window.samples: true is not a whole number"),
    ("window.samples", 9.5, "window.samples: 9.5 is not a whole number"),
    ("window.snap_index", 4.0, "window.snap_index: 4.0 is not a whole number"),
    ("mu.1", True, "mu.1: true is not a number"),
    ("mu.1", "1.5", 'mu.1: "1.5" is not a number'),
    pytest.param("mu.1", 10**400, "mu.1: an integer of 401 digits is not a finite number",
                 id="mu.1-huge-integer"),
    ("c", True, "c: true is not a number"),
    ("window.offset_weights", [1.0] * 9, "window.offset_weights: sum to 9; the offset is "
     "their weighted average, so they must be >= 0 and sum to 1"),
    ("window.offset_weights", [0.5] * 3, "window.offset_weights: has shape (3,); the "
     "window needs (9,)"),
    ("window.channels", ["f_Fz", 2], "window.channels: must be a list of trace column"),
    # check said ok and the detector never fired (detection rate 0)
    ("window.channels", ["f_Fz", "f_Fz"], "window.channels: 'f_Fz' is given twice"),
    ("cov", 3, "cov: 3 is none of diag, band, full"),
    ("sigma.2", [1.0], "sigma.2: not a row of 18 numbers"),
    ("provenance", [1], "provenance: must be an object"),
    # A key of no model was read as absent, silently (a misspelt c_squared went unchecked).
    ("c_sqared", 1.0, "c_sqared: unknown key 'c_sqared' (did you mean 'c_squared'?); the "
     "keys of a snap model are format, version, window, cov, mu, sigma, p, c, c_squared, "
     "provenance"),
    ("window.spacing", 0.001, "window.spacing: unknown key 'spacing' (did you mean "
     "'spacing_s'?); the keys of the window are channels, samples, spacing_s, snap_index, "
     "offset_weights"),
    ("provenance.sweeps", "x", "provenance.sweeps: unknown key 'sweeps' (did you mean "
     "'sweep'?); the keys of the provenance are sweep, seeds, snaps, label"),
    # p edited alone: the run tests against c, which is the threshold of another p.
    ("provenance.task", 3, "provenance.task: 3 is not a task's name"),
    ("provenance.task_sha256", "abc", 'provenance.task_sha256: "abc" is not a sha256'),
    ("provenance.task_file", "", 'provenance.task_file: "" is not a path'),
    ("p", 0.999, "p: 0.999 disagrees with the stored threshold c = 5.899602167, which is "
     "that of p = 0.99 (the chi-square closed form for n = 18; p = 0.999 gives c = "
     "6.504797947). The run tests against c: to keep the model's test, set p back; for the "
     "test of p = 0.999, remake the model with `assembly-run learn snap --p 0.999`"),
])
def test_a_defect_of_the_model_file_is_named_by_its_key(tmp_path: Path, key: str,
                                                        value: object, says: str) -> None:
    """Every defect of a snap model is a ModelError naming the key path and what is wrong,
    never a model that runs wrong nor a traceback."""
    data = _edited(_model(tmp_path), key, value)
    with pytest.raises(ModelError) as info:
        SnapModel.from_json(data, "m.json")
    assert info.value.reason.startswith(says), info.value.reason
    assert str(info.value).startswith("m.json: ")


def test_the_threshold_tolerance_is_float_noise_not_a_second_p(tmp_path: Path) -> None:
    """c within 1e-9 (relative) of the threshold of p is read; beyond it, p is refused."""
    data = json.loads(json.dumps(_model(tmp_path).to_json()))
    for scale, ok in ((1 + 3e-10, True), (1 - 3e-10, True), (1 + 3e-9, False),
                      (1 - 3e-9, False)):
        data["c"] = threshold_for(0.99, 18) * scale
        data["c_squared"] = data["c"] ** 2
        if ok:
            assert SnapModel.from_json(data).c == data["c"]
        else:
            with pytest.raises(ModelError, match=r"p: 0\.99 disagrees with the stored threshold"):
                SnapModel.from_json(data)


def test_the_keys_read_are_the_keys_written(tmp_path: Path) -> None:
    from learn.snap_model import MODEL_KEYS, WINDOW_KEYS

    data = _model(tmp_path).to_json()
    assert tuple(data) == MODEL_KEYS and tuple(data["window"]) == WINDOW_KEYS


def test_the_shipped_model_loads() -> None:
    """tasks/models/snap.json: no key of no model, and its c is the threshold of its p."""
    from tests.paths import TASK_MODELS

    model = SnapModel.load(TASK_MODELS / "snap.json")
    assert model.p == 0.999999 and model.c == pytest.approx(threshold_for(0.999999, 18),
                                                            rel=1e-12)


def test_a_diag_model_with_numbers_off_the_diagonal_is_refused(tmp_path: Path) -> None:
    """``cov: diag`` says only variances were fitted: a symmetric entry off the diagonal
    (an edited file, or another fit's sigma under the wrong name) was read as it stood."""
    data = json.loads(json.dumps(_model(tmp_path).to_json()))
    assert data["cov"] == "diag"
    data["sigma"][0][1] = data["sigma"][1][0] = 1e-6
    with pytest.raises(ModelError) as info:
        SnapModel.from_json(data, "m.json")
    assert info.value.reason.startswith("cov: diag, but sigma.0.1 is 1e-06 (a diagonal "
                                        "covariance is 0 off its diagonal)")
    data["cov"] = "full"  # the same numbers as a full fit: read
    assert SnapModel.from_json(data, "m.json").cov == "full"


def test_a_missing_key_is_named(tmp_path: Path) -> None:
    data = json.loads(json.dumps(_model(tmp_path).to_json()))
    del data["window"]["spacing_s"]
    with pytest.raises(ModelError, match=r"window\.spacing_s: missing"):
        SnapModel.from_json(data)


def test_detector_fires_on_an_injected_snap_not_on_noise(tmp_path: Path) -> None:
    model = _model(tmp_path)
    hit = evaluate_run(model, synthetic_run(100, snap_time_s=0.7), ("push",))
    assert hit.detected_at_s is not None and 0.7 <= hit.detected_at_s <= 0.7 + 0.01
    assert hit.false_alarms == 0
    quiet = evaluate_run(model, synthetic_run(101, snap_time_s=None), ("push",))
    assert quiet.detected_at_s is None and quiet.false_alarms == 0
    assert np.min(quiet.d2) > model.c ** 2 * 10


def test_learn_and_evaluate_a_sweep_folder(tmp_path: Path) -> None:
    for s in range(6):
        write_run(tmp_path, synthetic_run(s, 0.4 + 0.05 * s))
    model = learn_from_sweep(tmp_path, cov="band", p=0.99, layout=LAYOUT)
    assert model.provenance["seeds"] == list(range(6)) and model.cov == "band"
    figures, _ = evaluate(model, tmp_path, ("push",))
    assert figures["detection_rate"] == 1.0 and figures["false_alarms"] == 0
    assert figures["pushing_minutes"] == pytest.approx(6 * 1.199 / 60, abs=1e-3)


def test_the_model_records_the_task_it_was_learned_on(tmp_path: Path) -> None:
    """The provenance named only the sweep folder: now the task's name, its file and the
    sha256 of the text the sweep ran (its sweep.json), which --evaluate compares with its
    sweep's."""
    import hashlib

    from learn.snap import other_task_note
    from learn.sweep_manifest import read_manifest
    from learn.traces import SweepRuns
    from tests.learn.synthetic import TASK, TASK_SOURCE, write_manifest

    def sweep(folder: Path) -> SweepRuns:  # its manifest alone: what the note compares
        return SweepRuns(folder, read_manifest(folder), [], (), 0)

    train = tmp_path / "train"
    for s in range(3):
        write_run(train, synthetic_run(s, 0.4 + 0.05 * s))
    model = learn_from_sweep(train, layout=LAYOUT)
    assert model.provenance["task"] == TASK
    assert model.provenance["task_sha256"] == hashlib.sha256(TASK_SOURCE.encode()).hexdigest()
    # and the file it ran (check and run compare a task with it: tests/cli/test_model_notes.py)
    assert model.provenance["task_file"] == f"{TASK}.task"
    back = SnapModel.from_json(model.to_json())
    assert back.provenance == model.provenance
    assert other_task_note(model, sweep(train)) is None
    other = tmp_path / "other"
    write_manifest(other, task="peg_in_hole", source="task peg_in_hole\n")
    assert other_task_note(model, sweep(other)) == (
        "the model was learned on the task 'synthetic', the sweep ran 'peg_in_hole': these "
        "figures measure it on another task's runs")
    edited = tmp_path / "edited"
    write_manifest(edited, source=TASK_SOURCE + "# edited\n")
    note = other_task_note(model, sweep(edited))
    assert note is not None and note.startswith(
        f"the model was learned on another text of the task 'synthetic' (sha256 "
        f"{model.provenance['task_sha256'][:12]}, the sweep's ")
    # An older model records no task: nothing to compare, no note.
    data = json.loads(json.dumps(model.to_json()))
    del data["provenance"]["task"], data["provenance"]["task_sha256"]
    assert other_task_note(SnapModel.from_json(data), sweep(other)) is None


def test_evaluate_refuses_a_spacing_the_traces_cannot_sample(tmp_path: Path) -> None:
    """1.5 control periods between samples: check refuses such a model in a task, and
    --evaluate had rounded it to 2 and reported a detection rate of 0 for it."""
    for s in range(2):
        write_run(tmp_path, synthetic_run(s, 0.5))
    data = json.loads(json.dumps(_model(tmp_path).to_json()))
    data["window"]["spacing_s"] = 1.5 * PERIOD_S
    with pytest.raises(ValueError, match=r"not a whole number, from 1 to 10,000, of the "
                       r"robot's control periods \(1 ms\) in seed 0's trace"):
        evaluate(SnapModel.from_json(data), tmp_path, ("push",))


def test_a_folder_without_runs_is_a_model_error(tmp_path: Path) -> None:
    with pytest.raises(ModelError, match="not a sweep folder"):
        learn_from_sweep(tmp_path)


def test_a_trace_with_a_cell_that_is_no_number_is_named(tmp_path: Path) -> None:
    """learn snap said 'could not convert string ... at row 599' without the file."""
    from learn.traces import load_run

    run = tmp_path / "runs" / "0"
    run.mkdir(parents=True)
    (run / "summary.json").write_text(json.dumps({"seed": 0, "sim_truth": {}}))
    (run / "trace.json").write_text(json.dumps({"columns": ["time_s", "state", "f_Fz"],
                                                "states": ["push"]}))
    (run / "trace.csv").write_text("time_s,state,f_Fz\n0.0,0,hello\n")
    with pytest.raises(ModelError, match=r"runs/0/trace.csv: column f_Fz, line 2: 'hello' is "
                       r"not a number$"):
        load_run(run, ("f_Fz",))


def _edit_line(path: Path, line: int, column: int, cell: str) -> None:
    """Put ``cell`` at ``column`` (0-based) of ``line`` (1-based, the header is 1)."""
    lines = path.read_text().splitlines()
    cells = lines[line - 1].split(",")
    cells[column] = cell
    lines[line - 1] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")


def _damage(run: Path, how: str) -> None:
    """Damage one run folder of a synthetic sweep as a hand edit or a crash would."""
    summary, meta, trace = run / "summary.json", run / "trace.json", run / "trace.csv"
    cols = ["time_s", "state", "f_Fx", "f_Fz", "f_Mpsi"]
    if how == "no trace":
        trace.unlink()
        meta.unlink()
    elif how == "no trace.json":
        meta.unlink()
    elif how == "no summary":
        summary.unlink()
    elif how == "summary a folder":
        summary.unlink()
        summary.mkdir()
    elif how == "summary not JSON":
        summary.write_text("{nope")
    elif how == "summary a list":
        summary.write_text("[1, 2]")
    elif how == "summary without seed":
        summary.write_text(json.dumps({"sim_truth": {}}))
    elif how == "snap time a list":
        summary.write_text(json.dumps({"seed": 1, "sim_truth": {"snap_time_s": [0.5]}}))
    elif how == "trace.json a list":
        meta.write_text("[]")
    elif how == "columns a number":
        meta.write_text(json.dumps({"columns": 5, "states": ["push", "done"]}))
    elif how == "states a number":
        meta.write_text(json.dumps({"columns": cols, "states": 3}))
    elif how == "no Fz column":
        cols.remove("f_Fz")
        meta.write_text(json.dumps({"columns": cols, "states": ["push", "done"]}))
    elif how == "csv without Fz":
        trace.write_text("\n".join(",".join(r.split(",")[:3])
                                   for r in trace.read_text().splitlines()) + "\n")
    elif how == "csv empty":
        trace.write_text("")
    elif how == "csv a folder":
        trace.unlink()
        trace.mkdir()
    elif how == "csv header only":
        trace.write_text(",".join(cols) + "\n")
    elif how == "short row":
        lines = trace.read_text().splitlines()
        lines[5] = ",".join(lines[5].split(",")[:3])
        trace.write_text("\n".join(lines) + "\n")
    elif how == "state out of range":
        _edit_line(trace, 6, 1, "7")
    elif how == "time NaN":
        _edit_line(trace, 6, 0, "nan")
    elif how == "Fz infinite":
        _edit_line(trace, 10, 3, "inf")
    else:
        raise AssertionError(how)


@pytest.mark.parametrize(("how", "file", "words"), [
    ("no trace", "trace.csv", "no such file (nor trace.json): this run has a summary but no "
     "trace, though other runs of the sweep have one"),
    ("no trace.json", "trace.json", "no such file, though trace.csv is there"),
    ("no summary", "summary.json", "no such file: the run has a trace but no summary, so it "
     "did not finish; finish the sweep with 'assembly-run sweep --resume"),
    ("summary a folder", "summary.json", "a folder, not a run summary"),
    ("summary not JSON", "summary.json", "not JSON (Expecting property name"),
    ("summary a list", "summary.json", "not a run summary: a list, not a JSON object"),
    ("summary without seed", "summary.json", "seed: not a whole number"),
    ("snap time a list", "summary.json", "sim_truth.snap_time_s: not a finite number or null "
     "(got [0.5])"),
    ("trace.json a list", "trace.json", "not a trace's JSON object: a list"),
    ("columns a number", "trace.json", "columns: not a list of names (got 5)"),
    ("states a number", "trace.json", "states: not a list of names (got 3)"),
    ("no Fz column", "trace.json", "columns: no f_Fz (a sweep's trace has them; this one has "
     "time_s, state, f_Fx, f_Mpsi)"),
    ("csv without Fz", "trace.csv", "the header row has 3 columns where trace.json's columns "
     "have 5 (from column 4: f_Fz, f_Mpsi)"),
    ("csv empty", "trace.csv", "empty: no header row"),
    ("csv a folder", "trace.csv", "a folder, not a trace"),
    ("csv header only", "trace.csv", "no rows under the header"),
    ("short row", "trace.csv", "line 6 has 3 cells where the header has 5"),
    ("state out of range", "trace.csv", "column state, line 6: 7 is not the index of one of "
     "the 2 states trace.json lists (0 to 1)"),
    ("time NaN", "trace.csv", "column time_s, line 6: nan is not a finite number"),
    ("Fz infinite", "trace.csv", "column f_Fz, line 10: inf is not a finite number"),
])
def test_a_damaged_run_file_is_named(tmp_path: Path, how: str, file: str, words: str) -> None:
    """Each refusal names the one file at fault (and its key or column and line): learn
    snap said 'runs/1: a summary or trace.json: ...', blamed a missing trace for a missing
    summary, skipped a run whose trace.csv was a folder, learned from an empty trace, and
    failed with a traceback (exit 3) on a snap time or trace.json columns of another type."""
    for s in range(3):
        write_run(tmp_path, synthetic_run(s, 0.4 + 0.05 * s))
    _damage(tmp_path / "runs" / "1", how)
    with pytest.raises(ModelError) as caught:
        learn_from_sweep(tmp_path, layout=LAYOUT)
    assert caught.value.path == str(tmp_path / "runs" / "1" / file)
    assert caught.value.reason.startswith(words), caught.value.reason


def test_a_run_folder_with_no_file_yet_is_skipped(tmp_path: Path) -> None:
    """A seed's folder made before a stopped run wrote anything is no run (and no error)."""
    for s in range(3):
        write_run(tmp_path, synthetic_run(s, 0.4 + 0.05 * s))
    (tmp_path / "runs" / "3").mkdir()
    (tmp_path / "runs" / "notes.txt").write_text("not a run")
    assert learn_from_sweep(tmp_path, layout=LAYOUT).provenance["seeds"] == [0, 1, 2]
