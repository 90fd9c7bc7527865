"""End to end: task file -> CasADi controller -> state machine -> MuJoCo arm.

These runs are the project's claim in miniature: the e-stop task succeeds over several
seeds of the declared uncertainties, never passes its force limit, and the runtime's
verdict (from the sensor alone) agrees with the simulator's ground truth.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from runtime.run_options import RunOptions
from runtime.run_result import Status
from snapfit.report import timeline_text
from snapfit.runner import compile_for_scene, run_episode
from tests.golden import assert_golden
from tests.paths import beside_task_models

ROOT = Path(__file__).resolve().parents[2]
ESTOP = ROOT / "tasks" / "estop_button.yaml"
TASK_FILES = sorted([*(ROOT / "tasks").glob("*.yaml"), *(ROOT / "tasks").glob("*.task")])


@pytest.fixture(scope="module")
def compiled():  # type: ignore[no-untyped-def]
    return compile_for_scene(dsl.load(ESTOP))


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4, 5])
def test_estop_succeeds_and_agrees_with_truth(compiled, seed: int) -> None:  # type: ignore[no-untyped-def]
    """Seeded runs succeed within 10 s, under the force limit, seated and snapped in truth."""
    report = run_episode(compiled, seed, RunOptions())
    r = report.result
    assert r.status is Status.SUCCEEDED, r.reason
    assert report.sim_truth["seated"] and report.sim_truth["snapped"]
    assert r.cycle_time_s <= 10.0
    assert r.peak_force_n < compiled.task.robot.limits.max_force_n
    assert [v.name for v in r.states][-1] == "done"


def test_same_seed_same_run(compiled) -> None:  # type: ignore[no-untyped-def]
    """A run is reproducible from its seed: the same seed gives the same trace."""
    a = run_episode(compiled, 7, RunOptions()).result.trace.table()
    b = run_episode(compiled, 7, RunOptions()).result.trace.table()
    assert a.shape == b.shape
    assert (a == b).all()


def test_run_summary_golden(compiled, request: pytest.FixtureRequest) -> None:  # type: ignore[no-untyped-def]
    """The timeline a person reads, seed 0: states, exits and verdict (times to 0.1 s)."""
    report = run_episode(compiled, 0, RunOptions())
    lines = []
    for v in report.result.states:
        lines.append(f"{v.name:<16} start {v.t_start_s:5.1f} s  exit: {v.exit}")
    lines.append(f"success: {report.success}")
    lines.append(f"sim truth: seated {report.sim_truth['seated']}, "
                 f"snapped {report.sim_truth['snapped']}")
    assert_golden("run/estop_button_seed0.txt", "\n".join(lines) + "\n", request)
    assert "result: SUCCESS" in timeline_text(report)


@pytest.mark.parametrize("path", TASK_FILES, ids=[p.name for p in TASK_FILES])
def test_every_shipped_task_runs(path: Path) -> None:
    """Every file in tasks/, in both syntaxes, parses, compiles and succeeds (seed 0)."""
    report = run_episode(compile_for_scene(dsl.load(path)), 0, RunOptions())
    assert report.success, report.result.reason


def test_force_limit_stops_the_simulated_arm(tmp_path: Path) -> None:
    """With max_force below the 20 N push, the run stops the arm and names max_force."""
    text = ESTOP.read_text().replace("force: 60 N", "force: 15 N")
    path = beside_task_models(tmp_path) / "low_limit.yaml"
    path.write_text(text)
    report = run_episode(compile_for_scene(dsl.load(path)), 0, RunOptions())
    r = report.result
    assert r.status is Status.ABORTED
    assert r.abort is not None and r.abort.limit == "max_force"
    assert r.abort.measured > 15.0
    assert "max_force" in r.reason and r.states[-1].exit == "safety stop: max_force"
