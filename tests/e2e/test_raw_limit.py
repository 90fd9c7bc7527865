"""The safety stop on the unfiltered wrench: its own limit, or the filtered one when the
task declares none; the summary names the signal that tripped it."""

from __future__ import annotations

from pathlib import Path

import dsl
from runtime.run_options import RunOptions
from runtime.run_result import Status
from snapfit.runner import compile_for_scene, run_episode
from tests.paths import beside_task_models

ESTOP = Path(__file__).resolve().parents[2] / "tasks" / "estop_button.yaml"


def _run(tmp_path: Path, old: str, new: str):  # type: ignore[no-untyped-def]
    text = ESTOP.read_text()
    assert old in text
    path = beside_task_models(tmp_path) / "limits.yaml"
    path.write_text(text.replace(old, new))
    return run_episode(compile_for_scene(dsl.load(path)), 0, RunOptions()).result


def test_the_snap_impact_trips_a_raw_limit_the_filtered_signal_stays_under(
        tmp_path: Path) -> None:
    """Seed 0's snap peaks near 60 N unfiltered, 23 N filtered: a 40 N raw limit stops it."""
    r = _run(tmp_path, "raw_force: 120 N", "raw_force: 40 N")
    assert r.status is Status.ABORTED
    assert r.abort is not None and r.abort.limit == "max_raw_force"
    assert r.abort.measured > 40.0 and r.abort.threshold == 40.0
    assert r.peak_force_n < 40.0  # the filtered wrench never came near it
    assert r.summary()["abort"]["limit"] == "max_raw_force"


def test_without_a_raw_limit_the_filtered_limit_holds_the_raw_signal(tmp_path: Path) -> None:
    """No raw_force: the raw wrench is held to force (50 N here), not left unwatched."""
    no_raw = ESTOP.read_text().replace("    raw_force: 120 N\n    raw_torque: 10 N m\n", "")
    path = beside_task_models(tmp_path) / "no_raw.yaml"
    path.write_text(no_raw.replace("    force: 60 N\n", "    force: 50 N\n"))
    r = run_episode(compile_for_scene(dsl.load(path)), 0, RunOptions()).result
    assert r.status is Status.ABORTED
    assert r.abort is not None and r.abort.limit == "max_raw_force"
    assert r.abort.threshold == 50.0 and r.peak_force_n < 50.0
    assert r.peak_raw_force_n > 50.0
