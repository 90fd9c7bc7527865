"""The approach model: contact points read from a sweep folder, the profile arithmetic,
the JSON model's round trip and version check, and the task it writes.

The sweep folders are tiny and synthetic (three runs, a few hundred trace rows), built
here with known contact points, so each extracted number can be checked exactly.
"""

from __future__ import annotations

import csv
import json
import math
import re
import shlex
import shutil
from pathlib import Path
from typing import Any

import pytest

import dsl
import dsl.trace_csv
from dsl.control_modes import VelocityMode
from dsl.text.writer import write_task
from dsl.transient_contact import stiffness_from_impact
from learn.approach import (
    FORMAT,
    MODEL_KEYS,
    SETTINGS_KEYS,
    VERSION,
    ApproachModelError,
    GuardTiming,
    RunCap,
    fast_speed_m_s,
    fit_profile,
    learn_approach,
    load_model,
    load_profiles,
    save_model,
    stopping_distance_m,
)
from learn.approach_data import extract_contacts, impact_force, sweep_task
from learn.approach_task import apply_profiles, header
from learn.errors import ApproachDataError, ModelError
from learn.sweep_manifest import Manifest
from tests.no_hang import spoiled_trace, within
from tests.paths import TASKS

TASK = TASKS / "estop_button.task"
COLUMNS = ["time_s", "state", "y_x", "y_y", "y_z", "f_Fx", "f_Fy", "f_Fz",
           "wrench_raw_fx", "wrench_raw_fy", "wrench_raw_fz", "state_name"]
STATES = ["tilt_back", "y_search", "y_contact"]
# (seed, y where the far wall is met [m], raw Fy step at the contact [N])
RUNS = [(0, -0.002, 1.5), (1, 0.001, 2.0), (2, 0.0, 1.6)]
Y_START_M, V_Y = 0.019, -0.012
T_START_S = 1.0


def _write_run(folder: Path, seed: int, y_contact: float, step_n: float) -> None:
    """A run whose y_search slides from 19 mm at -12 mm/s and meets the wall at y_contact."""
    run = folder / "runs" / str(seed)
    run.mkdir(parents=True)
    t_end = T_START_S + (y_contact - Y_START_M) / V_Y
    n = round(t_end * 1000) + 50
    with (run / "trace.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for i in range(n + 1):
            t = i / 1000.0
            name = "tilt_back" if t < T_START_S else ("y_search" if t < t_end else "y_contact")
            y = Y_START_M + V_Y * max(0.0, min(t, t_end) - T_START_S)
            fy = step_n if t >= t_end - 0.0005 else 0.3  # 0.3 N friction, then the wall
            w.writerow([t, STATES.index(name), 0.0035, y, -0.001, 0, fy, 3, 0, fy, 3, name])
    # What a sweep with --traces writes beside the numbers: the column and state names.
    (run / "trace.json").write_text(json.dumps({"format": "snapfit-trace", "version": 1,
                                                "columns": COLUMNS, "states": STATES}))
    states = [
        {"name": "tilt_back", "t_start_s": 0.0, "t_end_s": T_START_S, "exit": "..."},
        {"name": "y_search", "t_start_s": T_START_S, "t_end_s": round(t_end, 3),
         "exit": "Fy > 3 N"},
        {"name": "y_contact", "t_start_s": round(t_end, 3), "t_end_s": t_end + 0.05,
         "exit": "final"},
    ]
    summary = {"seed": seed, "success": True, "states": states, "cycle_time_s": t_end + 0.05,
               "peak_force_n": 10.0 + seed,
               "sim_truth": {"peak_contact_force_n": 30.0 + seed, "goal_reached": True}}
    (run / "summary.json").write_text(json.dumps(summary))


@pytest.fixture()
def sweep(tmp_path: Path) -> Path:
    folder = tmp_path / "estop_button-sweep-x"
    folder.mkdir()
    # As `sweep` writes it (it lacked vary and traces, which the one reader of sweep.json,
    # learn.sweep_manifest, requires as `sweep --resume` always did).
    meta = Manifest(task="estop_button", file="tasks/estop_button.task",
                    source=TASK.read_text(), seeds=tuple(r[0] for r in RUNS), vary=(),
                    traces=True).to_json()
    (folder / "sweep.json").write_text(json.dumps(meta))
    for seed, y, step in RUNS:
        _write_run(folder, seed, y, step)
    return folder


def test_contact_points_are_the_output_where_the_guard_fired(sweep: Path) -> None:
    """Each run's y_search contact is y at the state's end; the impact is the raw step."""
    _, contacts, seeds = extract_contacts(sweep)
    assert seeds == [0, 1, 2]
    by_state = {c.search.state: c for c in contacts}
    # The task's guarded searches are found from its text, the lift's pull test included.
    assert set(by_state) == {"fast_z_search", "slow_z_search", "y_search", "x_search", "lift"}
    y = by_state["y_search"]
    assert y.search.output == "y" and y.search.speed_m_s == pytest.approx(-0.012)
    assert y.points == pytest.approx([r[1] for r in RUNS], abs=2e-5)
    assert y.starts == pytest.approx([Y_START_M] * 3)
    assert y.impacts == pytest.approx([r[2] - 0.3 for r in RUNS])
    # No run of this folder made the other searches' contacts.
    assert by_state["x_search"].points == []


def test_impact_force_ignores_the_baseline() -> None:
    """A 0.5 N friction baseline and noise below the onset are no contact."""
    import numpy as np

    flat = np.full(100, 0.5)
    assert impact_force(flat) is None
    stepped = flat.copy()
    stepped[80:] = 4.5
    assert impact_force(stepped) == pytest.approx(4.0)


def test_stopping_distance_and_impact_arithmetic() -> None:
    """d(v) = v (T + W/2 + t_det) + v^2/(2 a); the fast speed under F = v sqrt(m k)
    (the formula itself: tests/dsl/test_transient_contact.py)."""
    timing = GuardTiming(0.001, 0.010, 0.002, 2.0)
    assert timing.delay_s == pytest.approx(0.008)
    assert stopping_distance_m(-0.05, timing) == pytest.approx(0.05 * 0.008 + 0.0025 / 4.0)
    # The bound: 60 N / sqrt(4 kg * 1e6 N/m) = 30 mm/s, under 4 x 15 mm/s.
    assert fast_speed_m_s(-0.015, 4.0, 60.0, 4.0, 1e6) == pytest.approx(0.030)
    # A soft contact leaves the factor as the bound; never slower than the slow speed.
    assert fast_speed_m_s(-0.015, 4.0, 60.0, 4.0, 100.0) == pytest.approx(0.060)
    assert fast_speed_m_s(-0.015, 4.0, 1.0, 4.0, 1e6) == pytest.approx(0.015)


def test_a_fast_speed_stays_under_the_runs_own_impact_cap(sweep: Path) -> None:
    """A search whose own contact is soft (the fast task's drop onto the latch) goes no
    faster than the run's cap allows: the runtime caps a guarded move with the scene's
    stiffest contact at the raw force limit, so a faster profile was only capped at run
    time (and the shipped fast task failed its check --strict). Its own stiffness stays in
    the profile, and a cap above its own bound changes nothing."""
    y = next(c for c in extract_contacts(sweep)[1] if c.search.state == "y_search")
    timing = GuardTiming(0.001, 0.010, 0.001, 2.0)
    soft = fit_profile(y, timing, 4.0, 60.0, 2.0, 4.0, 500.0)
    capped = fit_profile(y, timing, 4.0, 60.0, 2.0, 4.0, 500.0, RunCap(2.2e6, 120.0))
    assert abs(soft.fast_speed) == pytest.approx(0.048)  # 4 x 12 mm/s: no bound at 500 N/m
    assert abs(capped.fast_speed) == pytest.approx(120.0 / math.sqrt(4.0 * 2.2e6))
    assert capped.stiffness_n_m == 500.0
    assert fit_profile(y, timing, 4.0, 60.0, 2.0, 4.0, 500.0, RunCap(1.0, 120.0)) == soft
    model = learn_approach(sweep, m_eff_kg=4.0).model
    assert model["settings"]["stiffest_contact_n_m"] == max(
        p["stiffness_n_m"] for p in model["profiles"].values())
    assert model["settings"]["raw_force_limit_n"] == 120.0  # limits raw_force 120 N


def test_profile_edge_is_spread_plus_stopping_distance(sweep: Path) -> None:
    """edge = max(mean + k sigma, max) + d(v_fast); its impact within the force limit."""
    model = learn_approach(sweep, m_eff_kg=4.0, k_sigma=2.0, speed_factor=4.0).model
    p = model["profiles"]["y_search"]
    pts = [r[1] for r in RUNS]
    mean = sum(pts) / 3
    std = math.sqrt(sum((x - mean) ** 2 for x in pts) / 2)
    timing = GuardTiming(0.001, 0.010, 0.001, 2.0)
    k = stiffness_from_impact(1.7, -0.012, 4.0)  # the stiffest of the three steps
    v_fast = fast_speed_m_s(-0.012, 4.0, 60.0, 4.0, k)
    assert p["contact_mean"] == pytest.approx(mean, abs=2e-5)
    assert p["contact_std"] == pytest.approx(std, abs=2e-5)
    assert p["fast_speed"] == pytest.approx(-v_fast)
    edge = max(mean + 2.0 * std, max(pts)) + stopping_distance_m(v_fast, timing)
    assert p["edge"] == pytest.approx(edge, abs=3e-5)
    assert p["fast"] is True
    assert p["impact_force_at_fast_n"] <= 60.0 + 1e-9
    assert model["seeds"] == [0, 1, 2] and len(model["task_sha256"]) == 64


def test_model_round_trip_and_version_refusal(sweep: Path, tmp_path: Path) -> None:
    """save -> load gives the same dict; another version or format is refused by name."""
    model = learn_approach(sweep, m_eff_kg=4.0).model
    path = tmp_path / "approach.json"
    save_model(model, path)
    assert load_model(path) == model
    assert model["format"] == FORMAT and model["version"] == VERSION
    path.write_text(json.dumps({**model, "version": VERSION + 1}))
    with pytest.raises(ApproachModelError, match="version 2 is not supported"):
        load_model(path)
    path.write_text(json.dumps({**model, "format": "other"}))
    with pytest.raises(ApproachModelError, match="not an approach model"):
        load_model(path)


def test_the_keys_read_are_the_keys_written(sweep: Path) -> None:
    """The reader's key tables are the writer's keys, so a model learn approach writes is
    never refused for a key it wrote."""
    model = learn_approach(sweep, m_eff_kg=4.0).model
    assert tuple(model) == MODEL_KEYS
    assert tuple(model["settings"]) == SETTINGS_KEYS
    assert load_model(TASKS / "models" / "approach.json")["format"] == FORMAT  # the shipped one


@pytest.mark.parametrize(("edit", "says"), [
    (lambda m: m.update(k_sigma=2.0),
     "k_sigma: unknown key 'k_sigma'; the keys of an approach model are format, version, "
     "task, task_file, task_sha256, task_model_sha256, sweep, seeds, params, settings, profiles"),
    (lambda m: m["settings"].update(k_sigam=3.0),
     "settings.k_sigam: unknown key 'k_sigam' (did you mean 'k_sigma'?); the keys of the "
     "settings are searches, k_sigma, speed_factor, effective_mass_kg, max_force_n, "
     "stiffest_contact_n_m, raw_force_limit_n, control_period_s, filter_window_s, "
     "detection_s, max_decel_m_s2, delay_s"),
    (lambda m: m["profiles"]["y_search"].update(fats=True),
     "profiles.y_search.fats: unknown key 'fats' (did you mean 'fast'?); the keys of a "
     "profile are state, output, guard, runs, contact_mean, contact_std, contact_min, "
     "contact_max, start_min, start_max, slow_speed, fast_speed, edge, margin, "
     "stopping_distance_m, stiffness_n_m, impact_force_at_fast_n, fast"),
    (lambda m: m["profiles"]["y_search"].pop("edge"),
     "profiles.y_search.edge: missing (`assembly-run learn approach` writes it)"),
    (lambda m: m.update(settings=[]),
     "settings: must be an object (what the model was fitted with: searches, k_sigma, "
     "speed_factor, effective_mass_kg, max_force_n, stiffest_contact_n_m, "
     "raw_force_limit_n, control_period_s, filter_window_s, detection_s, max_decel_m_s2, "
     "delay_s)"),
])
def test_an_unknown_key_is_refused_by_its_key_path(sweep: Path, tmp_path: Path, edit: Any,
                                                  says: str) -> None:
    """A misspelt key was read as absent, silently (the observation model refuses one):
    refused by its key path, with the keys there are."""
    model = learn_approach(sweep, m_eff_kg=4.0).model
    edit(model)
    path = tmp_path / "approach.json"
    path.write_text(json.dumps(model))
    with pytest.raises(ApproachModelError) as info:
        load_profiles(path)
    assert info.value.reason == says


@pytest.mark.parametrize(("field", "value", "says"), [
    # check said ok; the run overflowed the impact cap and moved the wrong way
    ("fast_speed", 1e308, "fast_speed 1e+308 m/s, beyond 5 m/s"),
    ("fast_speed", 0.05, "fast_speed +50 mm/s against slow_speed -12 mm/s"),
    ("stiffness_n_m", math.nan, "stiffness_n_m = nan, not a finite number"),
])
def test_a_profile_the_run_cannot_drive_is_refused(sweep: Path, tmp_path: Path, field: str,
                                                   value: float, says: str) -> None:
    model = learn_approach(sweep, m_eff_kg=4.0).model
    model["profiles"]["y_search"][field] = value
    path = tmp_path / "approach.json"
    path.write_text(json.dumps(model))
    with pytest.raises(ApproachModelError, match=re.escape(says)):
        load_profiles(path)


def test_profiled_task_names_the_profile_in_the_search(sweep: Path) -> None:
    """The written task's y_search names the model on its y velocity; nothing else changes:
    no state is added, and every other state and constraint is the task's own."""
    model = learn_approach(sweep, m_eff_kg=4.0).model
    base = dsl.load(TASK)
    task = apply_profiles(base, model, "models/m.json")
    again = dsl.load_text(write_task(task), "fast.task", syntax="task")
    assert list(again.states) == list(base.states)
    y = again.states["y_search"].constraints["y"]
    assert isinstance(y, VelocityMode)
    assert (y.profile, y.velocity_si) == ("models/m.json", -0.012)
    assert again.to_json_dict()["states"]["y_search"]["constraints"]["y"]["profile"] == \
        "models/m.json"
    unprofiled = again.to_json_dict()
    unprofiled["states"]["y_search"]["constraints"]["y"].pop("profile")
    assert unprofiled == {**base.to_json_dict(), "task": unprofiled["task"]}


def test_profiled_task_refuses_a_model_of_another_task(sweep: Path) -> None:
    """A profile for a state the task does not have (or moves otherwise) is refused."""
    model = learn_approach(sweep, m_eff_kg=4.0).model
    base = dsl.load(TASK)
    renamed = {("y_find" if n == "y_search" else n): s for n, s in base.states.items()}
    with pytest.raises(ApproachModelError, match="no state 'y_search' moving 'y'"):
        apply_profiles(base.model_copy(update={"states": renamed}), model, "m.json")


def test_learn_approach_command_writes_model_and_task(sweep: Path, tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    """The CLI writes the model and a task that reads back; it never overwrites a file. Its
    3 runs are too few, and the note cites the shipped model's 20 contacts per search."""
    from snapfit.cli import main

    out, task = tmp_path / "m.json", tmp_path / "fast.task"
    args = ["learn", "approach", "--from", str(sweep), "--out", str(out),
            "--search", "y_search", "--task", str(TASK), "--write-task", str(task)]
    # The source's snap model is named relative to the task's folder: refused where the
    # new task would not find it, before anything is written; accepted once it is there.
    assert main(args) == 2 and not out.exists() and not task.exists()
    (tmp_path / "models").mkdir()
    shutil.copy(TASK.parent / "models" / "snap.json", tmp_path / "models" / "snap.json")
    assert main(args) == 0
    assert ("note: y_search's profile is fitted from 3 contacts: too few to trust (the "
            "shipped model is fitted on 20 contacts)") in capsys.readouterr().err
    assert load_model(out)["settings"]["searches"] == ["y_search"]
    text = task.read_text()
    assert text.startswith("# GENERATED by `assembly-run learn approach`")
    assert "--search y_search" in text.splitlines()[1]
    fast = dsl.load(task)
    assert fast.task == "fast"
    y = fast.states["y_search"].constraints["y"]
    assert isinstance(y, VelocityMode) and y.profile == "m.json"  # beside the task
    assert main(args) == 2  # both exist now


def test_learn_approach_command_bad_input_is_exit_2(sweep: Path, tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    """A state that is no guarded search, or a folder that is no sweep: exit 2, one message."""
    from snapfit.cli import main

    assert main(["learn", "approach", "--from", str(sweep), "--out", str(tmp_path / "a.json"),
                 "--search", "push"]) == 2
    assert "--search push: not a guarded search of the task this sweep ran" in \
        capsys.readouterr().err
    assert main(["learn", "approach", "--from", str(sweep), "--out", str(tmp_path / "a.json"),
                 "--search", "y_serch"]) == 2
    assert "--search y_serch (did you mean 'y_search'?): not a guarded search" in \
        capsys.readouterr().err
    assert main(["learn", "approach", "--from", str(sweep), "--out", str(tmp_path / "a.json"),
                 "--k-sigma", "-1"]) == 2
    assert ("--k-sigma -1: it is at least 0 (the margin in standard deviations), a finite "
            "number") in capsys.readouterr().err
    assert main(["learn", "approach", "--from", str(tmp_path), "--out",
                 str(tmp_path / "b.json")]) == 2
    # tmp_path holds the sweep folder: the one it holds is named as what was meant.
    assert (f"--from {tmp_path}: not a sweep folder, but the folder a sweep was made in "
            f"(sweep --out); did you mean {sweep}?") in capsys.readouterr().err
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["learn", "approach", "--from", str(empty), "--out",
                 str(tmp_path / "b.json")]) == 2
    assert (f"--from {empty}: not a sweep folder: it holds neither sweep.json nor runs/"
            in capsys.readouterr().err)
    (empty / "runs").mkdir()  # runs but no manifest: learn approach needs the manifest
    assert main(["learn", "approach", "--from", str(empty), "--out",
                 str(tmp_path / "b.json")]) == 2
    assert (f"{empty / 'sweep.json'}: no such file, so not a sweep folder: give a folder "
            "that 'assembly-run sweep' made") in capsys.readouterr().err


@pytest.mark.parametrize(("edit", "says"), [
    ("{", "not JSON (Expecting property name enclosed in double quotes: line 1 column 2 "
          "(char 1))"),
    ("[]", "not a sweep manifest (format must be 'snapfit-sweep')"),
    ('{"file": "t.task"}', "not a sweep manifest (format must be 'snapfit-sweep')"),
    ({"version": 2}, "sweep manifest version 2 is not supported (this snapfit reads version "
                     "1): remake it with `assembly-run sweep`"),
    ({"source": None}, "no key 'source' (a sweep's manifest has it); give a folder that "
                       "'assembly-run sweep' made"),
    ({"file": 3}, "file: not a text (got 3); the manifest is the sweep's own record: undo "
                  "the edit, or start a new sweep"),
])
def test_a_damaged_sweep_json_is_named_in_words(edit: str | dict[str, Any], says: str,
                                                sweep: Path) -> None:
    """The request file's refusal is dsl.json_files.read_json_file's, as every JSON file's,
    and each defect says what the file should hold: it was "not a sweep folder's request
    file ([Errno 2] No such file or directory: '<the path again>')", and "('source')" for a
    missing key. It is read by learn.sweep_manifest, as `sweep --resume` reads it, in its
    words (it said "a list, not a sweep's request file" where the resume said "not a
    snapfit-sweep manifest", and took a file of another format)."""
    path = sweep / "sweep.json"
    if isinstance(edit, str):
        path.write_text(edit)
    else:
        meta = {**json.loads(path.read_text()), **edit}
        path.write_text(json.dumps({k: v for k, v in meta.items() if v is not None}))
    with pytest.raises(ApproachDataError) as info:
        sweep_task(sweep)
    assert info.value.path == str(path) and info.value.reason == says


def test_a_refusal_of_the_sweeps_task_text_names_sweep_json_not_the_task_file(
        sweep: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The task text a sweep keeps in sweep.json, edited into a mistake, was reported at
    tasks/estop_button.task (the file it was read from, which has none); now at
    SWEEP/sweep.json, its key source, the line and column in the text: exit 2."""
    from snapfit.cli import main

    path = sweep / "sweep.json"
    meta = json.loads(path.read_text())
    meta["source"] = meta["source"].replace("-> fast_z_search", "-> nowhere", 1)
    path.write_text(json.dumps(meta))
    lines = meta["source"].splitlines()
    line = next(i for i, t in enumerate(lines) if "-> nowhere" in t)
    assert main(["learn", "approach", "--from", str(sweep), "--out",
                 str(tmp_path / "a.json")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{path}: source, line {line + 1}, column "
                          f"{lines[line].index('nowhere') + 1}: error: unknown state "), err
    assert "tasks/estop_button.task" not in err
    assert not (tmp_path / "a.json").exists()


def test_a_damaged_trace_is_exit_2_naming_its_file_column_and_line(
        sweep: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """learn approach reads the runs as learn snap does (learn.traces): a cell that is no
    number in a column the contacts come from was exit 3 (KeyError 'y_y': the column was
    dropped as not numeric), and a missing trace.json went unnoticed."""
    from snapfit.cli import main

    path = sweep / "runs" / "1" / "trace.csv"
    rows = list(csv.reader(path.open(newline="")))
    rows[40][COLUMNS.index("y_y")] = "hello"
    with path.open("w", newline="") as f:
        csv.writer(f).writerows(rows)
    assert main(["learn", "approach", "--from", str(sweep), "--out",
                 str(tmp_path / "a.json")]) == 2
    assert f"{path}: column y_y, line 41: 'hello' is not a number" in capsys.readouterr().err
    assert not (tmp_path / "a.json").exists()
    with path.open("w", newline="") as f:  # mended; now the other file of run 2 goes
        rows[40][COLUMNS.index("y_y")] = "0.0"
        csv.writer(f).writerows(rows)
    (sweep / "runs" / "2" / "trace.json").unlink()
    with pytest.raises(ModelError, match=r"trace\.json: no such file, though trace\.csv is"):
        extract_contacts(sweep)


@pytest.mark.parametrize("kind", ["pipe", "too large"])
def test_a_trace_csv_that_is_a_pipe_or_too_large_is_exit_2_naming_it(
        sweep: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch, kind: str) -> None:
    """learn approach reads a run's trace.csv as learn snap does (dsl.trace_csv): a FIFO
    blocked it for ever and a file of any size was read; now each is refused in the JSON
    files' words, exit 2 naming the file, no model written."""
    from snapfit.cli import main

    path = sweep / "runs" / "0" / "trace.csv"  # the first read
    says = spoiled_trace(path, kind, monkeypatch)
    with within(20):
        assert main(["learn", "approach", "--from", str(sweep), "--out",
                     str(tmp_path / "a.json")]) == 2
    assert capsys.readouterr().err == f"assembly-run: error: {path}: {says}\n"
    assert not (tmp_path / "a.json").exists()


def test_learn_approach_command_writes_the_yaml_twin(sweep: Path, tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    """--write-yaml writes the same task as the .task it writes (read back, compared), with
    a header naming the command; without --write-task it is refused (exit 2)."""
    from snapfit.cli import main

    out, task, twin = tmp_path / "m.json", tmp_path / "fast.task", tmp_path / "fast.yaml"
    base = ["learn", "approach", "--from", str(sweep), "--out", str(out), "--search", "y_search"]
    assert main([*base, "--write-yaml", str(twin)]) == 2
    assert "--write-yaml needs --write-task" in capsys.readouterr().err
    assert not out.exists() and not twin.exists()
    (tmp_path / "models").mkdir()
    shutil.copy(TASK.parent / "models" / "snap.json", tmp_path / "models" / "snap.json")
    assert main([*base, "--task", str(TASK), "--write-task", str(task),
                 "--write-yaml", str(twin)]) == 0
    assert dsl.load(twin) == dsl.load(task)
    assert "--write-yaml" in twin.read_text().splitlines()[1]
    y = dsl.load(twin).states["y_search"].constraints["y"]
    assert isinstance(y, VelocityMode) and y.profile == "m.json"


def test_the_header_names_the_command_as_typed_and_the_folder_it_was_typed_in(
        sweep: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Run with relative paths, the header names them as typed (another checkout of the
    project remakes its own files with it) and the folder they are relative to, as a
    trailing shell comment; run again from that folder, the command writes the same files."""
    from snapfit.cli import main

    work = tmp_path / "work"
    (work / "models").mkdir(parents=True)
    shutil.copy(TASK.parent / "models" / "snap.json", work / "models" / "snap.json")
    shutil.copy(TASK, work / "plain.task")
    shutil.move(sweep, work / "sweep")
    typed = {"--from": "sweep", "--out": "m.json", "--task": "plain.task",
             "--write-task": "fast.task", "--write-yaml": "fast.yaml"}
    monkeypatch.chdir(work)
    assert main(["learn", "approach", "--search", "y_search",
                 *[x for option, path in typed.items() for x in (option, path)]]) == 0
    made = {name: (work / name).read_text() for name in ("m.json", "fast.task", "fast.yaml")}
    command = made["fast.task"].splitlines()[1].removeprefix("#   ")
    assert command == made["fast.yaml"].splitlines()[1].removeprefix("#   ")
    assert command.endswith(f"  # run in {shlex.quote(str(work))}")
    argv = shlex.split(command, comments=True)
    assert argv[:3] == ["assembly-run", "learn", "approach"]
    assert {o: argv[argv.index(o) + 1] for o in typed} == typed
    for name in made:
        (work / name).unlink()
    assert main(argv[1:]) == 0
    assert {name: (work / name).read_text() for name in made} == made


def test_the_header_names_the_model_as_typed_like_its_command(
        sweep: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A relative --out: the header's model line named it by its absolute path (this
    checkout's), while the command above it kept it as typed with the folder it is from."""
    from snapfit.cli import main

    shutil.copytree(TASK.parent / "models", tmp_path / "models")
    (tmp_path / "out").mkdir()
    monkeypatch.chdir(tmp_path)
    assert main(["learn", "approach", "--search", "y_search", "--from", str(sweep),
                 "--out", "out/m.json", "--task", str(TASK), "--write-task", "fast.task"]) == 0
    header = (tmp_path / "fast.task").read_text().splitlines()
    assert " --out out/m.json " in header[1] and "# run in" in header[1]
    assert header[2] == "# The guarded searches use the learned speed profiles of out/m.json"


def test_a_command_of_absolute_paths_names_no_folder(sweep: Path, tmp_path: Path) -> None:
    from snapfit.cli import main

    shutil.copytree(TASK.parent / "models", tmp_path / "models")
    shutil.copy(TASK, tmp_path / "plain.task")
    assert main(["learn", "approach", "--search", "y_search", "--from", str(sweep),
                 "--out", str(tmp_path / "m.json"), "--task", str(tmp_path / "plain.task"),
                 "--write-task", str(tmp_path / "fast.task")]) == 0
    command = (tmp_path / "fast.task").read_text().splitlines()[1]
    assert "# run in" not in command and f"--from {sweep}" in command


def test_learn_approach_never_writes_one_path_twice_nor_a_model_a_task_cannot_take(
        sweep: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--out and --write-task on one path wrote the model, then the task over it (the model
    was lost); a --task whose states are not the sweep's left the model written and then
    failed with exit 3. Both are refused (exit 2) with nothing written."""
    from snapfit.cli import main

    (tmp_path / "models").mkdir()
    shutil.copy(TASK.parent / "models" / "snap.json", tmp_path / "models" / "snap.json")
    same = tmp_path / "same.task"
    base = ["learn", "approach", "--from", str(sweep), "--search", "y_search", "--task",
            str(TASK)]
    assert main([*base, "--out", str(same), "--write-task", str(same)]) == 2
    assert "name the same file" in capsys.readouterr().err and not same.exists()
    out, task = tmp_path / "m.json", tmp_path / "fast.task"
    peg = TASK.parent / "peg_in_hole.task"
    assert main(["learn", "approach", "--from", str(sweep), "--search", "y_search",
                 "--task", str(peg), "--out", str(out), "--write-task", str(task)]) == 2
    err = capsys.readouterr().err
    assert f"--task {peg}: " in err and "nothing was written" in err
    assert not out.exists() and not task.exists()


def _sweep_with_params(sweep: Path, params: dict[str, str]) -> Path:
    """``sweep`` with its task's y_search speed a parameter, run with ``params``."""
    source = TASK.read_text().replace(
        "param level_speed", "param y_speed = -12 mm/s\nparam level_speed", 1).replace(
        "    move y at -12 mm/s\n", "    move y at y_speed\n", 1)
    meta = Manifest(task="estop_button", file="tasks/estop_button.task", source=source,
                    seeds=tuple(r[0] for r in RUNS), vary=(), traces=True,
                    params=tuple(params.items())).to_json()
    (sweep / "sweep.json").write_text(json.dumps(meta))
    return sweep


def test_the_fit_uses_the_sweeps_param_overrides_and_the_model_records_them(
        sweep: Path) -> None:
    """A sweep run with --param y_speed=-10 mm/s ran its y search at 10 mm/s: the fit's slow
    speed is that one, not the text's declared 12 mm/s, and the model and the task header
    name the override (the declared text alone would not make the runs again)."""
    _sweep_with_params(sweep, {"y_speed": "-10 mm/s"})
    ran, contacts, _ = extract_contacts(sweep)
    assert ran.params == {"y_speed": "-10 mm/s"}
    y = next(c for c in contacts if c.search.state == "y_search")
    assert y.search.speed_m_s == pytest.approx(-0.010)
    model = learn_approach(sweep, m_eff_kg=4.0, searches=["y_search"]).model
    assert model["params"] == {"y_speed": "-10 mm/s"}
    assert model["profiles"]["y_search"]["slow_speed"] == pytest.approx(-0.010)
    assert "--param 'y_speed=-10 mm/s')." in header("m.json", "cmd", model)
    assert "--param" not in header("m.json", "cmd", {**model, "params": {}})


def test_an_override_the_task_refuses_names_the_manifests_key(sweep: Path) -> None:
    _sweep_with_params(sweep, {"y_speed": "3 N"})
    with pytest.raises(ApproachDataError, match=r"sweep\.json: params\.y_speed: 'y_speed' is "
                                                r"a velocity"):
        extract_contacts(sweep)


def test_a_model_of_bad_params_is_refused(sweep: Path, tmp_path: Path) -> None:
    path = tmp_path / "approach.json"
    save_model({**learn_approach(sweep, m_eff_kg=4.0).model, "params": {"y_speed": 3}}, path)
    with pytest.raises(ApproachModelError, match="params: must be an object of name: value"):
        load_model(path)
    older = learn_approach(sweep, m_eff_kg=4.0).model
    del older["params"]  # a model from before the key: no overrides
    save_model(older, path)
    assert "params" not in load_model(path)


def _with_models(folder: Path) -> Path:
    """``folder`` with the e-stop task's snap model beside it (as the written task needs)."""
    (folder / "models").mkdir(parents=True, exist_ok=True)
    shutil.copy(TASK.parent / "models" / "snap.json", folder / "models" / "snap.json")
    return folder


def test_a_task_other_than_the_one_the_sweep_ran_is_warned_of(
        sweep: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A --task of another design took the profiles learned on the sweep's task without a
    word (exit 0). It is written still (a search may be shared on purpose), with a warning
    naming both files; the sweep's own task, even with other comments, is no other task."""
    from snapfit.cli import main

    work = _with_models(tmp_path / "w")
    other = work / "other.task"
    other.write_text(TASK.read_text().replace("    move y at -12 mm/s\n",
                                              "    move y at -10 mm/s\n", 1))
    commented = work / "commented.task"
    commented.write_text("# my own copy\n" + TASK.read_text())
    base = ["learn", "approach", "--from", str(sweep), "--search", "y_search"]
    for n, given in enumerate((TASK, commented)):
        assert main([*base, "--out", str(work / f"m{n}.json"), "--task", str(given),
                     "--write-task", str(work / f"fast{n}.task")]) == 0
        assert "warning" not in capsys.readouterr().err
    assert main([*base, "--out", str(work / "m.json"), "--task", str(other),
                 "--write-task", str(work / "fast.task")]) == 0
    err = capsys.readouterr().err
    assert (f"warning: --task {other} is not the task the sweep ran (the text of "
            f"tasks/estop_button.task that {sweep / 'sweep.json'} keeps): the profiles are "
            "learned on that design, not this one;") in err
    assert (work / "fast.task").is_file()


def test_the_sweeps_own_task_is_no_other_task_under_its_param_overrides(
        sweep: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The --task file is read without the sweep's --param overrides, so it is compared
    with the sweep's text read without them: the same file is no other task."""
    from snapfit.cli import main

    _sweep_with_params(sweep, {"y_speed": "-10 mm/s"})
    work = _with_models(tmp_path / "w")
    own = work / "own.task"
    own.write_text(json.loads((sweep / "sweep.json").read_text())["source"])
    assert main(["learn", "approach", "--from", str(sweep), "--search", "y_search",
                 "--out", str(work / "m.json"), "--task", str(own),
                 "--write-task", str(work / "fast.task")]) == 0
    assert "warning" not in capsys.readouterr().err


def test_a_sweep_without_traces_says_so(sweep: Path, tmp_path: Path,
                                        capsys: pytest.CaptureFixture[str]) -> None:
    """No run with a trace was refused as "...no trace, though other runs of the sweep have
    one"; it is now refused in learn snap's words. One run without: the message as before."""
    from snapfit.cli import main

    args = ["learn", "approach", "--from", str(sweep), "--out", str(tmp_path / "m.json")]
    for name in ("trace.csv", "trace.json"):
        (sweep / "runs" / "0" / name).unlink()
    assert main(args) == 2
    assert "this run has a summary but no trace, though other runs of the sweep have one" \
        in capsys.readouterr().err
    for seed in (1, 2):
        for name in ("trace.csv", "trace.json"):
            (sweep / "runs" / str(seed) / name).unlink()
    assert main(args) == 2
    assert capsys.readouterr().err.endswith(
        f"{sweep}: no run has a trace; sweep with --traces\n")
    assert not (tmp_path / "m.json").exists()


def test_an_interrupted_sweep_is_read_as_learn_snap_reads_it(
        sweep: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A run with its trace but no summary (a killed sweep's) was skipped, where learn snap
    refuses it: refused in its words, naming `sweep --resume`. Seeds of sweep.json that
    have no run (a sweep stopped before them) are learned without, with a note saying
    how many, as learn snap learns without them."""
    from snapfit.cli import main

    args = ["learn", "approach", "--from", str(sweep), "--out", str(tmp_path / "m.json"),
            "--search", "y_search"]
    summary = sweep / "runs" / "2" / "summary.json"
    kept = summary.read_text()
    summary.unlink()
    assert main(args) == 2
    assert capsys.readouterr().err.endswith(
        f"{summary}: no such file: the run has a trace but no summary, so it did not finish; "
        f"finish the sweep with 'assembly-run sweep --resume {sweep}'\n")
    summary.write_text(kept)
    meta = json.loads((sweep / "sweep.json").read_text())
    (sweep / "sweep.json").write_text(json.dumps({**meta, "seeds": [0, 1, 2, 3, 4, 5]}))
    assert main(args) == 0
    assert ("note: 3 of the sweep's 6 seeds have no run under runs/ (the sweep was stopped "
            "before them, or their folders were moved out): the profiles are fitted on the "
            f"other 3; for all of them, finish the sweep with 'assembly-run sweep --resume "
            f"{sweep}' and learn again") in capsys.readouterr().err
    (tmp_path / "m.json").unlink()
    (sweep / "sweep.json").write_text(json.dumps(meta))
    assert main(args) == 0
    assert "have no run" not in capsys.readouterr().err


@pytest.mark.parametrize(("option", "name", "says"), [
    ("--write-task", "fast.yaml", "--write-task {}: it is written in the .task syntax, and a "
                                  "task file is read in the syntax its suffix picks; give a "
                                  "path ending in .task"),
    ("--write-yaml", "fast.task", "--write-yaml {}: it is written in the YAML syntax, and a "
                                  "task file is read in the syntax its suffix picks; give a "
                                  "path ending in .yaml or .yml"),
    ("--write-yaml", "fast.json", None),
])
def test_a_written_file_must_end_as_its_syntax(option: str, name: str, says: str | None,
                                               sweep: Path, tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    """--write-task w3.yaml wrote .task text that `check` then read as YAML and refused."""
    from snapfit.cli import main

    work = _with_models(tmp_path)
    paths = {"--write-task": work / "fast.task", "--write-yaml": work / "fast.yaml"}
    paths[option] = work / name
    argv = ["learn", "approach", "--from", str(sweep), "--search", "y_search", "--out",
            str(work / "m.json"), "--task", str(TASK),
            *[x for o, p in paths.items() for x in (o, str(p))]]
    assert main(argv) == 2
    if says is not None:
        assert capsys.readouterr().err.endswith(says.format(paths[option]) + "\n")
    assert not any(p.exists() for p in [work / "m.json", *paths.values()])


def test_a_yml_twin_is_written(sweep: Path, tmp_path: Path) -> None:
    from snapfit.cli import main

    work = _with_models(tmp_path)
    assert main(["learn", "approach", "--from", str(sweep), "--search", "y_search", "--out",
                 str(work / "m.json"), "--task", str(TASK), "--write-task",
                 str(work / "fast.task"), "--write-yaml", str(work / "fast.yml")]) == 0
    assert dsl.load(work / "fast.yml") == dsl.load(work / "fast.task")


def test_the_yaml_twin_is_refused_where_its_files_are_not(
        sweep: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--write-yaml into a folder without the task's models/ was written, and `check` then
    failed on the snap model; refused as --write-task is. A folder with them but not
    --write-task's is refused too: the twin names the approach model as the task does."""
    from snapfit.cli import main

    work = _with_models(tmp_path / "w")
    twin = tmp_path / "elsewhere" / "fast.yaml"
    twin.parent.mkdir()
    argv = ["learn", "approach", "--from", str(sweep), "--search", "y_search", "--out",
            str(work / "m.json"), "--task", str(TASK), "--write-task",
            str(work / "fast.task"), "--write-yaml", str(twin)]
    assert main(argv) == 2
    assert (f"--write-yaml {twin}: the task names snap model models/snap.json relative to "
            f"its own folder, and {twin.parent} has none;") in capsys.readouterr().err
    _with_models(twin.parent)
    assert main(argv) == 2
    assert (f"--write-yaml {twin}: the YAML twin names the approach model as the task does "
            f"(m.json, relative to its own folder), which from {twin.parent} is not --out "
            f"{work / 'm.json'}; write it in --write-task's folder, {work}") \
        in capsys.readouterr().err
    assert not any(p.exists() for p in (work / "m.json", work / "fast.task", twin))


def test_each_search_left_unfitted_is_named_with_why(
        sweep: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """With the default searches, one whose guard never fired (the e-stop's fast_z_search)
    was left out without a word; each gets a note. One that --search named, too."""
    from snapfit.cli import main

    assert main(["learn", "approach", "--from", str(sweep), "--out",
                 str(tmp_path / "m.json")]) == 0
    err = capsys.readouterr().err
    for state, guard in [("fast_z_search", "Fz > 5 N"), ("slow_z_search", "Fz > 3 N"),
                         ("x_search", "Fx > 3 N"), ("lift", "Fz < -5 N")]:
        assert (f"note: {state} is not fitted: fewer than 2 contacts on its guard ({guard} "
                "ended it in 0 of 3 runs)\n") in err
    assert "y_search is not fitted" not in err
    assert main(["learn", "approach", "--from", str(sweep), "--out", str(tmp_path / "n.json"),
                 "--search", "y_search", "--search", "x_search"]) == 0
    err = capsys.readouterr().err
    assert "note: x_search is not fitted" in err and "fast_z_search" not in err
    with pytest.raises(ApproachModelError, match=r"no guarded search made contact in 2 or "
                                                 r"more runs \(x_search: Fx > 3 N ended it in "
                                                 r"0 of 3 runs\)"):
        learn_approach(sweep, m_eff_kg=4.0, searches=["x_search"])
