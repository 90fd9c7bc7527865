"""A run's records (runtime.run_result, runtime.run_options): the summary's JSON form and
the options' defaults."""

from __future__ import annotations

import json
import math

from runtime.run_options import MAX_EPISODE_S, RunOptions
from runtime.run_result import RunResult, Status
from runtime.trace import SafetyStop, StateVisit, Trace, TraceLayout


def _result(**changes: object) -> RunResult:
    fields: dict[str, object] = dict(
        status=Status.ABORTED, final_state=None, reason="safety stop",
        states=(StateVisit("down", 0.0, 1.25, "safety stop: max_force"),),
        cycle_time_s=1.2500004, peak_force_n=61.123456, peak_torque_nm=0.1234567,
        abort=SafetyStop("max_force", 61.123456, 60.0, "N", "down", 1.25),
        trace=Trace(TraceLayout(6, ("z",), (False,)), ("down",)))
    fields.update(changes)
    return RunResult(**fields)  # type: ignore[arg-type]


def test_the_summary_is_json_rounded_with_the_abort_and_no_truth() -> None:
    out = _result(stored={"z0": math.nan, "f": 1.23456789012}).summary()
    json.dumps(out, allow_nan=False)  # a valid JSON document: NaN became null
    assert out["success"] is False and out["status"] == "aborted"
    assert (out["cycle_time_s"], out["peak_force_n"], out["peak_torque_nm"]) == (
        1.25, 61.1235, 0.12346)
    assert out["abort"]["limit"] == "max_force"
    assert out["stored"] == {"z0": None, "f": 1.234567890}
    assert "tree" not in out and "speed_caps" not in out and "sim_truth" not in out


def test_success_is_a_final_state_marked_success_only() -> None:
    assert _result(status=Status.SUCCEEDED, abort=None).success
    for status in (Status.FAILED, Status.PAUSED, Status.ABORTED, Status.RUNNING):
        assert not _result(status=status).success


def test_the_default_options_change_nothing_and_cut_a_run_at_the_episode_limit() -> None:
    o = RunOptions()
    assert o.max_episode_s == MAX_EPISODE_S == 120.0
    assert (o.stop_at, o.resume, o.router, o.timed) == (None, None, None, False)
