"""Learned approach profiles (``move OUT at V profile "FILE"``): the model file found relative
to the task file and refused with a position at the quoted path when it cannot drive the
state, and the per-tick driver that moves fast until the edge and slow after it."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import dsl
from dsl.errors import TaskFileError
from runtime.profiles import ProfileDriver, SpeedProfile, load_speed_profiles
from tests.golden import assert_golden
from tests.paths import beside_task_models

ROOT = Path(__file__).resolve().parents[2]
FAST = ROOT / "tasks" / "estop_button_fast.task"
MODEL = ROOT / "tasks" / "models" / "approach.json"
NAMED = 'move y at -12 mm/s profile "models/approach.json"'


def _model() -> dict[str, Any]:
    data: dict[str, Any] = json.loads(MODEL.read_text(encoding="utf-8"))
    return data


def _task_with(tmp_path: Path, line: str, model: dict[str, Any] | str | None) -> dsl.Task:
    """The shipped fast task in ``tmp_path``, y_search's velocity line replaced by ``line``
    (the other searches name the shipped model);
    ``model`` written to tmp_path/m.json (JSON data, or raw text) unless None."""
    text = FAST.read_text(encoding="utf-8")
    assert NAMED in text
    path = beside_task_models(tmp_path) / "t.task"  # the other searches find theirs
    path.write_text(text.replace(NAMED, line), encoding="utf-8")
    if model is not None:
        raw = model if isinstance(model, str) else json.dumps(model)
        (tmp_path / "m.json").write_text(raw, encoding="utf-8")
    return dsl.load(path)


def test_the_shipped_fast_task_drives_its_three_searches() -> None:
    """Each profiled search gets the model's fast speed and edge, and its own slow speed
    (x_search has no fast phase in the model, so the task does not name it there)."""
    profiles = load_speed_profiles(dsl.load(FAST))
    model = _model()["profiles"]
    assert set(profiles) == {"slow_z_search", "y_search", "drop"}
    [y] = profiles["y_search"]
    assert (y.output, y.slow, y.fast, y.edge) == (
        "y", -0.012, model["y_search"]["fast_speed"], model["y_search"]["edge"])
    assert y.has_fast_phase
    assert load_speed_profiles(dsl.load(ROOT / "tasks" / "estop_button.task")) == {}


def _bad(tmp_path: Path, line: str, model: dict[str, Any] | str | None) -> str:
    task = _task_with(tmp_path, line, model)
    with pytest.raises(TaskFileError) as info:
        load_speed_profiles(task)
    [d] = info.value.diagnostics
    assert d.pos is not None and d.pos.file == str(tmp_path / "t.task")
    assert d.key_path.endswith(".profile")
    return d.render().replace(str(tmp_path), "<tmp>")


def test_every_bad_profile_is_refused_at_the_quoted_path(
        tmp_path: Path, request: pytest.FixtureRequest) -> None:
    """Missing file, not JSON, another format, a broken profile, no profile for the state,
    another output, another direction, a velocity read from a signal: one message each,
    with the caret under the path's opening quote (golden)."""
    good = _model()
    other_output = json.loads(json.dumps(good))
    other_output["profiles"]["y_search"]["output"] = "x"
    no_state = json.loads(json.dumps(good))
    del no_state["profiles"]["y_search"]
    broken = json.loads(json.dumps(good))
    broken["profiles"]["y_search"]["edge"] = "3 mm"
    named = 'move y at -12 mm/s profile "m.json"'
    cases = {
        "missing file": (named, None),
        "not JSON": (named, "{not json"),
        "another format": (named, {**good, "format": "snapfit-snap-model"}),
        "a broken profile": (named, broken),
        "no profile for the state": (named, no_state),
        "another output": (named, other_output),
        "another direction": ('move y at 12 mm/s profile "m.json"', good),
        "a velocity read from a signal": ('move y at -1 mm/s/s * time_in_state - 12 mm/s '
                                          'profile "m.json"', good),
    }
    texts = []
    for i, (what, (line, model)) in enumerate(cases.items()):
        folder = tmp_path / str(i)
        folder.mkdir()
        texts.append(f"--- {what}\n{_bad(folder, line, model).replace(f'<tmp>/{i}', '<tmp>')}")
    assert_golden("runtime/profile_errors.txt", "\n".join(texts) + "\n", request)


def test_a_profile_without_a_fast_phase_runs_the_state_slow(tmp_path: Path) -> None:
    """A model whose profile has no fast phase is accepted; the driver does nothing."""
    model = _model()
    model["profiles"]["y_search"]["fast"] = False
    task = _task_with(tmp_path, 'move y at -12 mm/s profile "m.json"', model)
    [y] = load_speed_profiles(task)["y_search"]
    assert not y.has_fast_phase
    assert not ProfileDriver((y,), {"y": 0}, np.zeros(1), np.zeros(1))


def _driver(edge: float, slow: float, fast: float, y0: float
            ) -> tuple[ProfileDriver, np.ndarray, np.ndarray]:
    y, ff = np.array([0.0, y0]), np.array([7.0, slow])
    d = ProfileDriver((SpeedProfile("y", fast, slow, edge, True),), {"x": 0, "y": 1}, y, ff)
    return d, y, ff


def test_the_driver_is_fast_until_the_edge_then_slow_for_good() -> None:
    """Entered above the edge of a downward search: the fast speed until y passes the edge,
    then the slow one, which stays when force control pushes y back over the edge."""
    d, y, ff = _driver(edge=0.003, slow=-0.012, fast=-0.024, y0=0.019)
    d.enter()
    assert ff.tolist() == [7.0, -0.024] and d.fast
    y[1] = 0.0031
    d.update()
    assert ff[1] == -0.024
    y[1] = 0.003
    d.update()
    assert ff.tolist() == [7.0, -0.012] and not d.fast
    y[1] = 0.004  # pushed back: no second fast phase within the visit
    d.update()
    assert ff[1] == -0.012
    d.enter()  # a new visit starts fast again
    assert ff[1] == -0.024


def test_the_driver_mirrors_for_an_upward_search_and_starts_slow_past_the_edge() -> None:
    d, y, ff = _driver(edge=-0.003, slow=0.01, fast=0.02, y0=-0.01)
    d.enter()
    assert ff[1] == 0.02
    y[1] = -0.002
    d.update()
    assert ff[1] == 0.01
    d, y, ff = _driver(edge=0.003, slow=-0.012, fast=-0.024, y0=0.001)
    d.enter()  # already inside the region: slow from the start
    assert ff[1] == -0.012 and not d.fast


def test_the_fast_phase_the_impact_cap_is_predicted_at() -> None:
    """What check caps: the law's ff with the fast speed in the profiled output's place (a
    copy), and that place with its model file; at run time, the places fast right now."""
    y, ff = np.array([0.0, 0.019]), np.array([7.0, -0.012])
    d = ProfileDriver((SpeedProfile("y", -0.024, -0.012, 0.003, True, "m.json"),),
                      {"x": 0, "y": 1}, y, ff)
    law = np.array([7.0, -0.012])
    fast, places = d.fast_phase_ff(law)
    assert fast.tolist() == [7.0, -0.024] and law.tolist() == [7.0, -0.012]
    assert places == {1: "m.json"}
    assert d.fast_now() == {}
    d.enter()
    assert d.fast_now() == {1: "m.json"}
    y[1] = 0.0
    d.update()
    assert d.fast_now() == {}
    slow_only = ProfileDriver((SpeedProfile("y", -0.012, -0.012, 0.003, False, "m.json"),),
                              {"x": 0, "y": 1}, y, ff)
    assert slow_only.fast_phase_ff(law)[1] == {}
