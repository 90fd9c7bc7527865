"""The executor on a kinematic fake robot: transitions, force control, safety, trace."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from dsl.expression_tree import Compare, Name, Num
from dsl.model import Transition
from runtime.executor import Executor, run
from runtime.run_options import Resume, RunOptions
from runtime.run_result import Status
from solver.compile import compile_task
from tests.runtime.fake_robot import FakeRobot
from tests.runtime.tasks import N, S, probe_task

SLOT = (np.array([0.5, 0.0, 0.1]), np.eye(3))
Q0 = np.array([0.51, 0.005, 0.1 + 0.15 + 0.05, 0.0, 0.0, np.pi])


def _run(task=None, **opts):  # type: ignore[no-untyped-def]
    compiled = compile_task(task or probe_task(), {"slot": SLOT})
    robot = FakeRobot(Q0, floor_z_m=0.1)
    return run(compiled, robot, RunOptions(**opts)), robot


def test_state_sequence_and_force_setpoint() -> None:
    """approach -> down (guarded) -> press -> done; the pressed force settles at 10 N."""
    result, robot = _run()
    assert result.status is Status.SUCCEEDED
    assert [v.name for v in result.states] == ["approach", "down", "press", "done"]
    assert result.states[1].exit == "Fz > 3 N"
    fz = result.trace.column("wrench_fz")
    assert abs(fz[-1] - 10.0) < 0.2
    assert robot.stopped


def test_position_state_reaches_its_setpoint() -> None:
    """In approach, x and y go to the slot's axis and the switch turns upright (psi = 0)."""
    result, _ = _run()
    state = result.trace.column("state")
    first_down = int(np.argmax(state == 1))
    y = result.trace.group("y")[first_down]
    np.testing.assert_allclose(y[[0, 1, 3, 4, 5]], 0.0, atol=2e-3)
    assert abs(y[2] - 0.02) < 3e-4


def test_force_limit_stops_the_robot_and_says_which() -> None:
    """A press setpoint above max_force aborts with limit 'max_force' and the robot stopped."""
    result, robot = _run(probe_task(press_n=30.0, max_force_n=20.0))
    assert result.status is Status.ABORTED
    assert result.abort is not None and result.abort.limit == "max_force"
    assert result.abort.measured > 20.0
    assert robot.stopped
    assert "max_force" in result.reason


def test_stop_at_pauses_on_entry() -> None:
    """stop_at='press' ends the run as PAUSED, the state list ending with 'press'."""
    result, _ = _run(stop_at="press")
    assert result.status is Status.PAUSED
    assert result.states[-1].name == "press"


def test_trace_saves_csv_and_json(tmp_path: Path) -> None:
    """The trace is a CSV with a time column and a JSON that describes its columns."""
    result, _ = _run()
    csv_path, meta_path = result.trace.save(tmp_path)
    header = csv_path.read_text().splitlines()[0].split(",")
    assert header[0] == "time_s" and header[-1] == "state_name"
    meta = json.loads(meta_path.read_text())
    assert meta["rows"] == result.trace.n_rows
    assert meta["columns"] == header


class _DivergingRobot(FakeRobot):
    """A fake robot whose wrench turns NaN after 0.1 s, as a diverging simulation would."""

    def step(self) -> None:
        super().step()
        if self.t > 0.1:
            self._w[:] = np.nan


def test_divergence_stops_the_robot_and_says_so() -> None:
    """A non-finite reading aborts the run with limit 'diverged' and stops the robot."""
    compiled = compile_task(probe_task(), {"slot": SLOT})
    robot = _DivergingRobot(Q0, floor_z_m=0.1)
    result = run(compiled, robot, RunOptions())
    assert result.status is Status.ABORTED
    assert result.abort is not None and result.abort.limit == "diverged"
    assert robot.stopped
    assert result.states[-1].exit == "safety stop: diverged"


# --- exits other than the happy path ---------------------------------------------------------

def _with_state(name: str, **changes):  # type: ignore[no-untyped-def]
    """The probe task with state ``name`` changed (a pydantic copy, fields replaced)."""
    task = probe_task()
    states = dict(task.states)
    states[name] = states[name].model_copy(update=changes)
    return task.model_copy(update={"states": states})


_NEVER = Compare(op="<", left=Name(id="time"), right=Num(value_si=-1.0, dims=S))


def test_timeout_leaves_for_its_target_at_the_timeout() -> None:
    """approach whose exit never holds: after its 2 s timeout the run enters 'failed'."""
    result, robot = _run(_with_state("approach", transitions=(Transition(
        condition=_NEVER, target="down"),)))
    assert result.status is Status.FAILED
    assert [v.name for v in result.states] == ["approach", "failed"]
    first = result.states[0]
    assert first.exit == "timeout 2 s"
    assert abs(first.t_end_s - 2.0) <= 0.0011  # the first tick at or past 2 s
    assert result.final_state == "failed"
    assert result.states[-1].exit == "final"
    assert robot.stopped


def test_fail_if_guard_wins_over_the_transitions() -> None:
    """down with fail_if Fz > 1 N: the guard fires before the Fz > 3 N exit can."""
    guard = Compare(op=">", left=Name(id="Fz"),
                    right=Num(value_si=1.0, dims=N, unit_text="N", written=1.0))
    result, _ = _run(_with_state("down", fail_if=(guard,), on_failure="failed"))
    assert result.status is Status.FAILED
    assert [v.name for v in result.states] == ["approach", "down", "failed"]
    assert result.states[1].exit == "fail_if Fz > 1 N"
    # The guard fired on the first tick the felt force passed 1 N (long before 3 N): every
    # row of 'down' has Fz <= 1 N, the row of the switch already shows 'failed'.
    names = result.trace.state_names
    fz = result.trace.column("f_Fz")
    state = result.trace.column("state")
    assert fz[state == names.index("down")].max() <= 1.0
    first_failed = int(np.argmax(state == names.index("failed")))
    assert 1.0 < fz[first_failed] < 3.0


def test_episode_limit_fails_the_run_and_says_so_in_the_last_visit() -> None:
    """max_episode_s (0.5 s) cuts short a run whose state would go on for 2 s: FAILED, no
    final state, and its last visit says 'episode limit' (not 'paused')."""
    stuck = _with_state("approach", transitions=(Transition(condition=_NEVER, target="down"),))
    result, robot = _run(stuck, max_episode_s=0.5)
    assert result.status is Status.FAILED
    assert result.final_state is None
    last = result.states[-1]
    assert last.name == "approach"
    assert last.exit == "episode limit 0.5 s"
    assert "0.5 s" in result.reason
    assert abs(result.cycle_time_s - 0.5) <= 0.0021
    assert robot.stopped


def test_resume_from_a_pause_goes_on_as_the_uninterrupted_run() -> None:
    """stop_at='press', then resume in 'press' on the same robot: the same visits, the same
    times and the same pressed force as one uninterrupted run; earlier visits and peaks are
    carried over from the Resume record."""
    whole, _ = _run()
    compiled = compile_task(probe_task(), {"slot": SLOT})
    robot = FakeRobot(Q0, floor_z_m=0.1)
    paused = run(compiled, robot, RunOptions(stop_at="press"))
    assert paused.status is Status.PAUSED
    resume = Resume(state="press", visits=paused.states[:-1],
                    peak_force_n=paused.peak_force_n, peak_torque_nm=paused.peak_torque_nm)
    resumed = run(compiled, robot, RunOptions(resume=resume))
    assert resumed.status is Status.SUCCEEDED
    assert [v.name for v in resumed.states] == [v.name for v in whole.states]
    assert [v.exit for v in resumed.states] == [v.exit for v in whole.states]
    for a, b in zip(resumed.states, whole.states, strict=True):
        assert abs(a.t_start_s - b.t_start_s) < 1e-9 and abs(a.t_end_s - b.t_end_s) < 1e-9
    assert abs(resumed.trace.column("wrench_fz")[-1] - whole.trace.column("wrench_fz")[-1]) < 1e-3
    assert resumed.peak_force_n == pytest.approx(whole.peak_force_n, rel=1e-3)
    # The resumed trace starts where the pause was: at the entry into 'press'.
    assert resumed.trace.column("time_s")[0] == pytest.approx(paused.states[-1].t_start_s)


# --- the signal buffer -----------------------------------------------------------------------

def test_conditions_read_the_tick_buffers_themselves() -> None:
    """The executor's signal buffer IS the tick's output buffers (no copy), its arrays cannot
    be rebound, and a compiled condition sees a value written into the tick's buffer."""
    compiled = compile_task(probe_task(), {"slot": SLOT})
    ex = Executor(compiled, FakeRobot(Q0, floor_z_m=0.1), RunOptions())
    ex.setup()
    assert ex.signals.y is ex.tick.out_y
    assert ex.signals.f_y is ex.tick.out_fy
    assert ex.signals.y_ref is ex.tick.in_yref
    with pytest.raises(dataclasses.FrozenInstanceError):
        ex.signals.y = np.zeros(6)  # type: ignore[misc]
    down_exit, _ = ex.exits[compiled.state_index("down")].transitions[0]
    iz = compiled.output_names.index("z")
    ex.tick.out_fy[iz] = 2.0
    assert down_exit.fn() is False
    ex.tick.out_fy[iz] = 4.0
    assert down_exit.fn() is True
