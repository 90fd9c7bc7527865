"""rate(out) and stalled(out, bound, time): the velocity signals of runtime.motion."""

from __future__ import annotations

import numpy as np

from dsl.expression_parser import parse_expression
from dsl.model import Transition
from runtime.executor import run
from runtime.motion import RATE_WINDOW_S, RateTracker, StallDetector
from runtime.run_options import RunOptions
from runtime.run_result import Status
from solver.compile import compile_task
from tests.runtime.fake_robot import FakeRobot
from tests.runtime.tasks import probe_task
from tests.runtime.test_executor import Q0, SLOT


def test_rate_is_the_change_over_its_window() -> None:
    """Outputs moving at 10 mm/s and -2 rad/s read those rates once the window is full,
    and 0 before they move (the ring starts full of the first value)."""
    y, rate = np.zeros(2), np.zeros(2)
    tracker = RateTracker(y, rate, 0.001)
    tracker.start()
    tracker.update()
    assert rate.tolist() == [0.0, 0.0]
    for k in range(1, 40):
        y[:] = [0.010 * k * 0.001, -2.0 * k * 0.001]
        tracker.update()
    assert np.allclose(rate, [0.010, -2.0])
    assert RATE_WINDOW_S == 0.010


def test_stalled_needs_the_whole_time_below_the_bound() -> None:
    """One tick above the bound starts the count again; reset() (state entry) too."""
    speed = [0.0]
    det = StallDetector(lambda: speed[0], lambda: 0.5e-3, 3)
    for v, fired in ((0.0, False), (0.0, False), (1e-3, False), (0.0, False), (0.0, False),
                     (0.0, True)):
        speed[0] = v
        det.update()
        assert det.fired() is fired
    det.reset()
    assert not det.fired()


def test_a_press_ends_when_the_tool_has_stopped_moving() -> None:
    """press: force z 10 N, until stalled(z, 1 mm/s, 0.1 s): it ends once the floor holds
    the tool, not before 0.1 s and long before its 1 s, with the force near 10 N."""
    task = probe_task()
    press = task.states["press"]
    stalled = parse_expression("stalled(z, 1 mm/s, 0.1 s)")
    press = press.model_copy(update={"transitions": (Transition(condition=stalled,
                                                                target="done"),)})
    task = task.model_copy(update={"states": {**task.states, "press": press}})
    result = run(compile_task(task, {"slot": SLOT}), FakeRobot(Q0, floor_z_m=0.1),
                 RunOptions())
    assert result.status is Status.SUCCEEDED, result.reason
    visit = result.states[2]
    assert visit.name == "press" and visit.exit == "stalled(z, 1 mm/s, 0.1 s)"
    assert 0.1 <= visit.t_end_s - visit.t_start_s < 0.8
    assert abs(result.trace.column("wrench_fz")[-1] - 10.0) < 1.0
