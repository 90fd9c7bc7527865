"""The executor on a kinematic fake robot: transitions, force control, safety, trace."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from runtime.executor import RunOptions, Status, run
from solver.compile import compile_task
from tests.runtime.fake_robot import FakeRobot
from tests.runtime.tasks import probe_task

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
