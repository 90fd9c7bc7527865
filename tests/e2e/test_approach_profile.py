"""End to end: the shipped fast task's searches run their learned profiles on the MuJoCo arm.

Same seed, same scene: the profiled slide of tasks/estop_button_fast.task is shorter
than that of tasks/estop_button.task, the searched output moves at the fast speed before
the profile's edge and at the state's own speed after it, the searches still end on their own
force guards, and the verdict still agrees with the simulator's truth.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import dsl
from runtime.profiles import load_speed_profiles
from runtime.run_options import RunOptions
from runtime.run_result import Status
from snapfit.runner import compile_for_scene, run_episode

ROOT = Path(__file__).resolve().parents[2]
FAST = ROOT / "tasks" / "estop_button_fast.task"
BASE = ROOT / "tasks" / "estop_button.task"
SEED = 4


def _durations(states: tuple) -> dict[str, float]:  # type: ignore[type-arg]
    return {v.name: v.t_end_s - v.t_start_s for v in states}


@pytest.fixture(scope="module")
def pair():  # type: ignore[no-untyped-def]
    fast = run_episode(compile_for_scene(dsl.load(FAST)), SEED, RunOptions())
    base = run_episode(compile_for_scene(dsl.load(BASE)), SEED, RunOptions())
    return fast, base


def test_profiled_searches_are_shorter_and_still_end_on_their_guards(pair) -> None:  # type: ignore[no-untyped-def]
    fast, base = pair
    assert fast.result.status is Status.SUCCEEDED, fast.result.reason
    assert fast.sim_truth["seated"] and fast.sim_truth["snapped"]
    assert fast.result.cycle_time_s < base.result.cycle_time_s
    t_fast, t_base = _durations(fast.result.states), _durations(base.result.states)
    assert t_fast["y_search"] < t_base["y_search"] - 0.1
    exits = {v.name: v.exit for v in fast.result.states}
    assert exits["y_search"] == "Fy > 3 N" and exits["drop"] == "Fz > 3 N"


def test_the_output_moves_fast_before_the_edge_and_slow_after(pair) -> None:  # type: ignore[no-untyped-def]
    """y's rate in y_search, from the trace: the fast speed well before the edge, the slow
    one between the edge and the contact."""
    fast, _ = pair
    [p] = load_speed_profiles(dsl.load(FAST))["y_search"]
    trace = fast.result.trace
    table = trace.table()
    names = list(trace.state_names)
    rows = table[:, trace.slices["state"].start] == names.index("y_search")
    t = table[rows, trace.slices["time"].start]
    y = table[rows, trace.slices["y"].start + 1]  # outputs x y z ...: y is the second
    rate = np.gradient(y, t)
    before = (y > p.edge + 0.002) & (t > t[0] + 0.05)  # past the arm's take-up
    after = (y < p.edge - 0.0005) & (t < t[-1] - 0.02)  # before the contact slows it
    assert before.sum() > 50 and after.sum() > 20
    assert np.median(rate[before]) == pytest.approx(p.fast, rel=0.1)
    assert np.median(rate[after]) == pytest.approx(p.slow, rel=0.15)


def test_the_learned_fast_speeds_are_under_the_runs_cap(pair) -> None:  # type: ignore[no-untyped-def]
    """learn approach keeps every fast speed under the run's impact cap (the scene's
    stiffest contact at the raw force limit): the run lowers none of them, and check
    predicts none at home (a model of drop at 90 mm/s was capped to 42 by the run)."""
    from snapfit.preflight import preflight

    fast, _ = pair
    assert [c for c in fast.result.speed_caps if c.profile is not None] == []
    assert [c for c in preflight(dsl.load(FAST)) if c.profile is not None] == []


def test_the_run_caps_a_fast_phase_as_check_predicts(tmp_path: Path) -> None:
    """A model whose drop goes at 90 mm/s (the learner's speed before it knew the run's
    cap) is capped at the state's entry, and the run names the profile; check's
    prediction at home is within a few percent of it."""
    import json

    from snapfit.preflight import preflight
    from tests.paths import TASK_MODELS, beside_task_models

    model = json.loads((TASK_MODELS / "approach.json").read_text(encoding="utf-8"))
    model["profiles"]["drop"]["fast_speed"] = -0.09
    (tmp_path / "edited.json").write_text(json.dumps(model), encoding="utf-8")
    drop = 'move z at -30 mm/s profile "models/approach.json"'
    text = FAST.read_text(encoding="utf-8")
    assert text.count(drop) == 1
    path = beside_task_models(tmp_path) / "t.task"
    path.write_text(text.replace(drop, 'move z at -30 mm/s profile "edited.json"'),
                    encoding="utf-8")
    task = dsl.load(path)
    run = run_episode(compile_for_scene(task), SEED, RunOptions())
    caps = {(c.state, c.output): c for c in run.result.speed_caps}
    run_cap = caps[("drop", "z")]
    assert run_cap.profile == "edited.json"
    assert run_cap.declared_m_s == pytest.approx(0.09)
    assert '90 mm/s (the fast phase of its profile "edited.json")' in run_cap.text()
    [home] = [c for c in preflight(task) if (c.state, c.output) == ("drop", "z")]
    assert home.profile == run_cap.profile
    assert home.capped_m_s == pytest.approx(run_cap.capped_m_s, rel=0.05)
