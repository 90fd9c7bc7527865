"""Setpoints that change in a state: the spiral's path, the wiggle, expressions of time.

The spiral and wiggle are checked against their formulas (runtime.setpoints), then run on
the kinematic fake robot: the outputs follow the moving setpoint, and a constant setpoint
still gives the very same law as before (nothing changes per tick for it).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from dsl.control_modes import Constraint, HoldMode, PositionMode, SpiralMode, WiggleMode
from dsl.expression_parser import parse_expression
from dsl.model import State, Transition
from runtime.executor import run
from runtime.run_options import RunOptions
from runtime.run_result import Status
from runtime.setpoints import spiral_point
from solver.compile import compile_task
from tests.runtime.fake_robot import FakeRobot
from tests.runtime.tasks import probe_task
from tests.runtime.test_executor import Q0, SLOT


def test_spiral_grows_as_the_square_root_of_time_then_circles() -> None:
    """r(t) = sqrt(pitch speed t / pi) until the radius, then r = radius; the fed-forward
    velocity has the spiral's speed everywhere, the centre included."""
    pitch, speed, radius = 0.001, 0.01, 0.003
    t_full = math.pi * radius**2 / (pitch * speed)
    for t in (0.0, 0.05, 0.5, 1.0, t_full * 0.99, t_full * 1.5, 10.0):
        dx, dy, vx, vy = spiral_point(t, pitch, speed, radius)
        want = min(math.sqrt(pitch * speed * t / math.pi), radius)
        assert math.hypot(dx, dy) == pytest_approx(want)
        assert math.hypot(vx, vy) == pytest_approx(speed)


def test_spiral_turns_are_one_pitch_apart() -> None:
    """Along one direction (angle 0 mod 2 pi) the spiral's radius grows by one pitch."""
    pitch, speed = 0.002, 0.01
    radii = []
    for turn in (1, 2, 3):
        angle = 2 * math.pi * turn  # angle = sqrt(4 pi v t / p) -> t
        t = angle**2 * pitch / (4 * math.pi * speed)
        dx, dy, _, _ = spiral_point(t, pitch, speed, 1.0)
        radii.append(math.hypot(dx, dy))
    assert np.allclose(np.diff(radii), pitch)


def pytest_approx(value: float) -> object:
    return pytest.approx(value, rel=1e-9, abs=1e-12)


def _patterned(constraints: dict[str, Constraint], seconds: float = 1.0):  # type: ignore[no-untyped-def]
    """The probe task whose first state is ``constraints`` for ``seconds``, then done."""
    task = probe_task()
    until = parse_expression(f"time_in_state > {seconds} s")
    first = State(constraints=constraints, transitions=(Transition(condition=until,
                                                                   target="done"),))
    task = task.model_copy(update={"states": {"approach": first}})
    compiled = compile_task(task, {"slot": SLOT})
    result = run(compiled, FakeRobot(Q0, floor_z_m=0.0), RunOptions())
    assert result.status is Status.SUCCEEDED, result.reason
    return result


def test_the_outputs_run_the_spiral_around_their_entry_values() -> None:
    """x and y follow the spiral's path to within a tenth of a millimetre (the velocity is
    fed forward); the largest distance from the entry point is the spiral's radius."""
    spiral = SpiralMode(partner="y", pitch_m=0.001, speed_m_s=0.01, radius_m=0.002)
    rest = {c: HoldMode() for c in ("z", "phi", "theta", "psi")}
    result = _patterned({"x": spiral, **rest}, 1.5)
    y = result.trace.group("y")
    t = result.trace.column("time_s")
    x0, y0 = y[0, 0], y[0, 1]
    want = np.array([spiral_point(ti - t[0], 0.001, 0.01, 0.002)[:2] for ti in t])
    got = y[:, :2] - [x0, y0]
    # The first 0.2 s: the arm takes up the motion.
    err = np.hypot(*(got - want)[t - t[0] > 0.2].T)
    assert err.max() < 1e-4
    assert abs(np.hypot(*got.T).max() - 0.002) < 1e-4


def test_a_wiggle_oscillates_at_its_amplitude_and_frequency() -> None:
    """psi swings +-2 deg at 2 Hz about its entry value."""
    wiggle = WiggleMode(amplitude_si=math.radians(2.0), frequency_hz=2.0)
    rest = {c: HoldMode() for c in ("x", "y", "z", "phi", "theta")}
    result = _patterned({"psi": wiggle, **rest}, 1.2)
    psi = result.trace.group("y")[:, 5]
    swing = psi - psi[0]
    assert abs(np.degrees(swing.max()) - 2.0) < 0.1
    assert abs(np.degrees(swing.min()) + 2.0) < 0.1
    t = result.trace.column("time_s")
    ups = t[1:][np.diff(np.sign(swing)) > 0]
    ups = ups[ups - t[0] > 0.1]  # past the start, where it rises from 0
    assert np.allclose(ups - t[0], [0.5, 1.0], atol=0.03)  # one period: 0.5 s, 2 Hz


def test_a_position_setpoint_may_ramp_with_time_in_state() -> None:
    """``move z by 10 mm/s * time_in_state``: z rises 10 mm in one second (less the lag
    of position control without feed-forward, 10 mm/s over 10 /s: 1 mm)."""
    ramp = PositionMode(setpoint_si=0.0, relative=True,
                        expr=parse_expression("10 mm/s * time_in_state"))
    rest = {c: HoldMode() for c in ("x", "y", "phi", "theta", "psi")}
    result = _patterned({"z": ramp, **rest}, 1.0)
    z = result.trace.group("y")[:, 2]
    assert abs((z[-1] - z[0]) - (0.010 - 0.001)) < 3e-4
