"""``assembly-run compare``: two tiny sweep folders side by side, and the timeline figure."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from learn.sweep_manifest import Manifest
from snapfit.cli import main
from snapfit.compare import exits_differ, figures, mean_timeline


def _sweep(root: Path, name: str, cycles: list[float], true_peak: float) -> Path:
    folder = root / name
    for seed, cycle in enumerate(cycles):
        run = folder / "runs" / str(seed)
        run.mkdir(parents=True)
        half = cycle / 2
        summary = {
            "seed": seed, "success": seed != 2, "cycle_time_s": cycle,
            "peak_force_n": 20.0 + seed,
            "sim_truth": {"peak_contact_force_n": true_peak + seed, "goal_reached": seed != 2},
            "states": [{"name": "search", "t_start_s": 0.0, "t_end_s": half, "exit": "a"},
                       {"name": "push", "t_start_s": half, "t_end_s": cycle, "exit": "b"}],
        }
        (run / "summary.json").write_text(json.dumps(summary))
    return folder


def test_figures_and_mean_timeline(tmp_path: Path) -> None:
    """Medians over the successful runs; true peak over all; mean start and duration."""
    a = _sweep(tmp_path, "a", [8.0, 9.0, 30.0], 70.0)
    rows = [json.loads(p.read_text()) for p in sorted(a.glob("runs/*/summary.json"))]
    f = figures(rows)
    assert f["runs"] == 3 and f["success"] == 2 and f["verdict_agrees_with_truth"] == 3
    assert f["cycle_time_s_median"] == pytest.approx(8.5)
    assert f["peak_contact_force_n_max"] == pytest.approx(72.0)
    assert mean_timeline(rows) == [("search", 0.0, pytest.approx(47.0 / 6)),
                                   ("push", pytest.approx(47.0 / 6), pytest.approx(47.0 / 6))]


def test_figures_are_the_sweep_reports_with_its_rounding(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """compare computed its own figures, unrounded (a cycle median of 8.5001234 s where the
    report says 8.5): each is now the report's own (snapfit.sweep.figures), in --json too;
    a summary without peak_torque_nm (which the summary check allows) is no crash."""
    from snapfit.sweep.figures import figures as report_figures

    a = _sweep(tmp_path, "a", [8.0001234, 9.0001234, 30.0], 70.123456)
    rows = [json.loads(p.read_text()) for p in sorted(a.glob("runs/*/summary.json"))]
    full = [{**r, "status": "succeeded", "reason": "", "peak_torque_nm": 0.5,
             "sampled_uncertainties": {}} for r in rows]
    report = report_figures(full)
    f = figures(rows)
    assert f == {key: report[key] for key in f}
    assert f["cycle_time_s_median"] == 8.5 and f["peak_contact_force_n_max"] == 72.12
    assert main(["compare", str(a), str(a), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["figures_a"] == f


def test_compare_command_prints_both_and_draws(tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    """Both sweeps' figures and their ratio; the PNG is written; a bad folder is exit 2."""
    a = _sweep(tmp_path, "a", [8.0, 9.0, 30.0], 70.0)
    b = _sweep(tmp_path, "b", [4.0, 4.5, 30.0], 72.0)
    png = tmp_path / "timeline.png"
    assert main(["compare", str(a), str(b), "--png", str(png), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["figures_b"]["cycle_time_s_median"] == pytest.approx(4.25)
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert main(["compare", str(a), str(b)]) == 0
    line = next(ln for ln in capsys.readouterr().out.splitlines()
                if ln.startswith("cycle_time_s_median"))
    assert line.split()[-1] == "0.500"
    assert main(["compare", str(a), str(tmp_path / "nowhere")]) == 2
    assert f"{tmp_path / 'nowhere'}: no such folder" in capsys.readouterr().err


def test_compare_lists_the_states_whose_exits_differ(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """B's push ended twice on its fallback (a, below, on every run of A): compare lists the
    push with both sweeps' counts, after the table, and in --json; the search, the same
    exit in both, is not listed."""
    a = _sweep(tmp_path, "a", [8.0, 9.0, 30.0], 70.0)
    b = _sweep(tmp_path, "b", [8.0, 9.0, 30.0], 70.0)
    for seed in (0, 2):
        path = b / "runs" / str(seed) / "summary.json"
        s = json.loads(path.read_text())
        s["states"][1]["exit"] = "timeout 2 s"
        path.write_text(json.dumps(s))
    assert main(["compare", str(a), str(b)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[-2:] == ["states whose exits differ (each exit and how often it was taken):",
                        "  push: A `b` 3; B `timeout 2 s` 2, `b` 1"]
    assert main(["compare", str(a), str(b), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["exits_differ"] == ["push"]
    assert printed["state_exits_b"] == {"search": {"a": 3}, "push": {"timeout 2 s": 2, "b": 1}}
    assert main(["compare", str(a), str(a)]) == 0
    assert "exits differ" not in capsys.readouterr().out


def test_exits_differ_by_share_of_the_visits_not_by_count() -> None:
    """A sweep twice the size, or a re-try adding visits to the one exit, is no difference;
    a state only one sweep entered is."""
    a = {"push": {"x": 2, "t": 1}, "seat": {"y": 3}}
    assert exits_differ(a, {"push": {"x": 4, "t": 2}, "seat": {"y": 5}}) == []
    assert exits_differ(a, {"push": {"x": 2, "t": 2}, "retry": {"z": 1}, "seat": {"y": 3}}) == [
        "push", "retry"]
    assert exits_differ(a, {"push": {"x": 3}}) == ["push", "seat"]


def test_compare_names_the_folders_and_notes_sweeps_of_other_seeds(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The table says which folder is A and which B; a pair of other seeds gets a note
    (each seed draws its own box and grasp), a pair of the same seeds none."""
    a = _sweep(tmp_path, "a", [8.0, 9.0, 30.0], 70.0)
    b = _sweep(tmp_path, "b", [4.0, 4.5, 30.0], 72.0)
    c = _sweep(tmp_path, "c", [4.0, 4.5], 72.0)
    assert main(["compare", str(a), str(b)]) == 0
    both = capsys.readouterr()
    assert both.out.startswith(f"A: {a}\nB: {b}\n") and both.err == ""
    assert main(["compare", str(a), str(c)]) == 0
    assert capsys.readouterr().err.startswith("note: the sweeps ran other seeds (3 and 2, 2 in "
                                              "common)")


def _with_manifest(folder: Path, task: str, seeds: int) -> Path:
    """``folder`` with the sweep.json of a sweep of ``seeds`` seeds of ``task``, and
    ``task`` in each of its summaries, as a sweep writes them."""
    manifest = Manifest(task=task, file=f"{task}.task", source="", seeds=tuple(range(seeds)),
                        vary=(), traces=False)
    (folder / "sweep.json").write_text(json.dumps(manifest.to_json()))
    for path in folder.glob("runs/*/summary.json"):
        path.write_text(json.dumps({**json.loads(path.read_text()), "task": task}))
    return folder


def test_compare_notes_an_unfinished_sweep(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    """A sweep with seeds of its manifest still without a summary (4 of 20): a note says
    its figures are of those runs and how to go on; in --json too, under notes."""
    a = _with_manifest(_sweep(tmp_path, "a", [8.0, 9.0, 30.0, 9.5], 70.0), "estop", 20)
    b = _with_manifest(_sweep(tmp_path, "b", [4.0, 4.5, 30.0, 4.2], 72.0), "estop", 4)
    assert main(["compare", str(a), str(b)]) == 0
    err = capsys.readouterr().err
    note = (f"note: A is unfinished: 4 of its 20 seeds have a summary, so its figures are of "
            f"those 4 (go on with: assembly-run sweep --resume {a})")
    assert err == note + "\n", err
    assert main(["compare", str(a), str(b), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["notes"] == [note]


def test_compare_notes_sweeps_of_other_tasks(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    a = _with_manifest(_sweep(tmp_path, "a", [8.0, 9.0], 70.0), "estop_button", 2)
    b = _with_manifest(_sweep(tmp_path, "b", [4.0, 4.5], 72.0), "peg_in_hole", 2)
    assert main(["compare", str(a), str(b)]) == 0
    assert capsys.readouterr().err == (
        "note: the sweeps are of other tasks (estop_button and peg_in_hole): their figures "
        "are of other assemblies, so the ratios compare no two designs of one task\n")


@pytest.mark.parametrize(("edit", "says"), [
    (lambda s: [1, 2, 3], "a list, not a JSON object"),
    (lambda s: None, "a NoneType, not a JSON object"),
    (lambda s: {k: v for k, v in s.items() if k != "sim_truth"}, "sim_truth: not a JSON object"),
    (lambda s: {**s, "peak_force_n": None},
     "peak_force_n: not a finite number >= 0 (got None)"),
    (lambda s: {**s, "cycle_time_s": -1.0}, "cycle_time_s: not a finite number >= 0 (got -1.0)"),
    # Inside the truth (compare read it unchecked: KeyError or TypeError, exit 3).
    (lambda s: {**s, "sim_truth": {"a": 1}}, "sim_truth.goal_reached: not true or false"),
    (lambda s: {**s, "sim_truth": {**s["sim_truth"], "peak_contact_force_n": [1]}},
     "sim_truth.peak_contact_force_n: not a finite number or null (got [1])"),
    (lambda s: {**s, "cycle_time_s": "fast"}, "cycle_time_s: not a finite number"),
    (lambda s: {**s, "states": [{"name": "search"}]}, "states[0].t_start_s: not a finite"),
    # The exits are counted (state_exits): a visit without one would be a KeyError.
    (lambda s: {**s, "states": [{**s["states"][0], "exit": None}]},
     "states[0].exit: not a text (got None)"),
])
def test_a_damaged_summary_is_bad_input_naming_the_file_and_key(
        edit: object, says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A summary that is JSON but not what a sweep writes was exit 3 deep in compare (a
    list, a null peak, no sim_truth): exit 2 with the file and the key."""
    a = _sweep(tmp_path, "a", [4.0, 5.0], 80.0)
    b = _sweep(tmp_path, "b", [3.0, 4.0], 81.0)
    path = a / "runs" / "1" / "summary.json"
    path.write_text(json.dumps(edit(json.loads(path.read_text()))))  # type: ignore[operator]
    assert main(["compare", str(a), str(b)]) == 2
    err = capsys.readouterr().err
    assert f"{path}: not a run summary as a sweep writes it (" in err and says in err


@pytest.mark.parametrize(("damage", "says"), [
    ("not JSON", "not JSON (Expecting property name enclosed in double quotes: line 1 "
                 "column 2 (char 1))"),
    ("folder", "a folder, not a run summary"),
])
def test_an_unreadable_summary_is_refused_in_read_json_files_words(
        damage: str, says: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Its words are dsl.json_files.read_json_file's, as every JSON file's: they were
    "unreadable summary ([Errno 21] Is a directory: '<the path again>')"."""
    a = _sweep(tmp_path, "a", [4.0, 5.0], 80.0)
    path = a / "runs" / "1" / "summary.json"
    path.unlink()
    if damage == "folder":
        path.mkdir()
    else:
        path.write_text("{")
    assert main(["compare", str(a), str(a)]) == 2
    assert capsys.readouterr().err == f"assembly-run: error: {path}: {says}\n"


def test_a_plot_name_with_no_picture_suffix_is_refused_before_any_work(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--png x.txt was matplotlib's 'Format txt is not supported' (exit 3)."""
    a = _sweep(tmp_path, "a", [4.0, 5.0], 80.0)
    assert main(["compare", str(a), str(a), "--png", str(tmp_path / "x.txt")]) == 2
    assert "--png draws a picture: give a file ending in .png, .svg, .pdf" in \
        capsys.readouterr().err
    assert not (tmp_path / "x.txt").exists()


def test_json_has_null_not_nan_when_no_run_succeeded(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A median of no successful runs is NaN, which json.dumps writes as NaN: not JSON."""
    a = _sweep(tmp_path, "a", [4.0, 5.0], 80.0)
    for p in (a / "runs").glob("*/summary.json"):
        p.write_text(json.dumps({**json.loads(p.read_text()), "success": False}))
    assert main(["compare", str(a), str(a), "--json"]) == 0
    out = capsys.readouterr().out
    assert "NaN" not in out
    json.loads(out, parse_constant=lambda c: pytest.fail(f"{c} in the JSON"))
