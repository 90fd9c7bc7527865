"""A real cell's imperfections in MujocoRobot: command latency, sensor range, drift, rate,
sensor latency; each one against the same run without it."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from sim import (
    TOOL_LENGTH_NOMINAL_M,
    FtSensorParams,
    MujocoRobot,
    nominal_frames,
)
from tests.sim.arm_in_scene import arm_in_scene, replays_exactly
from tests.sim.cartesian_press import press_at

_QDOT = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.5])


def _delayed_robot(latency_s: float, sensor: FtSensorParams | None = None,
                   period_s: float = 0.001) -> MujocoRobot:
    """The built-in arm at home in the nominal scene, with a command latency."""
    return arm_in_scene(sensor=sensor, period_s=period_s, latency_s=latency_s)[0]


def test_a_command_takes_effect_latency_later_and_stop_empties_the_line() -> None:
    robot = _delayed_robot(0.004)
    q_ref0 = robot.servo_references.copy()
    robot.command_joint_velocities(_QDOT)
    moved = []
    for _ in range(6):
        robot.step()
        moved.append(float(robot.servo_references[5] - q_ref0[5]))
    # Four steps of the old (zero) command, then the new one, 0.5 rad/s * 1 ms per step.
    assert moved[:4] == [0.0] * 4
    assert moved[4] == pytest.approx(0.0005) and moved[5] == pytest.approx(0.001)
    robot.stop()
    held = robot.servo_references.copy()
    for _ in range(6):
        robot.step()
    assert np.array_equal(robot.servo_references, held)  # nothing left in the line


def test_without_latency_a_command_takes_effect_in_its_own_step() -> None:
    robot = _delayed_robot(0.0)
    q_ref0 = robot.servo_references[5]
    robot.command_joint_velocities(_QDOT)
    robot.step()
    assert robot.servo_references[5] - q_ref0 == pytest.approx(0.0005)


def _press(sensor: FtSensorParams) -> tuple[MujocoRobot, list[float]]:
    robot, truth = arm_in_scene(sensor=sensor)
    slot_p, _ = nominal_frames(3)["slot"]
    above = slot_p + np.array([0.0, -0.019, TOOL_LENGTH_NOMINAL_M + 0.004])
    log = press_at(robot, truth, above, np.diag([1.0, -1.0, -1.0]), 25.0, 1.5)
    return robot, log.fz_raw_n


def test_each_axis_saturates_at_the_range() -> None:
    _, free = _press(FtSensorParams())
    _, clipped = _press(FtSensorParams(force_range_n=15.0))
    assert max(free) > 24.0
    # The tool hangs below the sensor: the channel already carries its weight (~2 N), and
    # pressing up first unloads it, so the tared contact force saturates at the range
    # plus the weight, flat (the press asks for 25 N).
    assert max(clipped) == pytest.approx(15.0 + 0.2 * 9.81, abs=0.1)
    assert sum(1 for f in clipped if f > max(clipped) - 0.05) > 50
    assert max(clipped) < max(free) - 9.0


def test_drift_is_a_seeded_random_walk_that_leaves_the_noise_stream_alone() -> None:
    def raw_series(drift: float, seed: int) -> np.ndarray:
        robot = arm_in_scene(sensor=FtSensorParams(noise_force_n=0.1, force_drift_n_per_s=drift,
                                                   seed=seed))[0]
        out = []
        for _ in range(4000):
            robot.step()
            out.append(robot.wrench_raw()[:3].copy())
        return np.array(out)

    still = raw_series(0.0, 5)
    drifting = raw_series(0.5, 5)
    bias = drifting - still  # the same noise both times: the difference is the bias alone
    assert np.array_equal(raw_series(0.5, 5), drifting)
    # A random walk with RMS 0.5 N per second: after 4 s, std 1 N per axis; a step of it
    # per sample is tiny (0.5 N * sqrt(1 ms / 1 s) = 0.016 N).
    assert 0.2 < np.abs(bias[-1]).max() < 4.0
    assert np.abs(np.diff(bias, axis=0)).max() < 0.1


def test_a_slow_sensor_holds_its_reading_between_samples() -> None:
    robot = arm_in_scene(sensor=FtSensorParams(noise_force_n=0.2, sample_period_s=0.004,
                                               seed=1))[0]
    raws = []
    for _ in range(40):
        robot.step()
        raws.append(robot.wrench_raw()[0])
    changes = sum(1 for a, b in itertools.pairwise(raws) if a != b)
    assert changes == pytest.approx(40 / 4, abs=1)


def test_a_sensor_latency_delays_the_reading() -> None:
    def fz(latency_s: float) -> list[float]:
        return _press(FtSensorParams(latency_s=latency_s))[1]

    now, late = fz(0.0), fz(0.005)
    first_now = next(i for i, f in enumerate(now) if f > 5.0)
    first_late = next(i for i, f in enumerate(late) if f > 5.0)
    assert first_late - first_now in (4, 5, 6)  # the same press, seen 5 ms later


def test_snapshots_carry_the_delay_lines() -> None:
    sensor = FtSensorParams(noise_force_n=0.3, force_drift_n_per_s=0.2, sample_period_s=0.002,
                            latency_s=0.003, seed=3)
    delayed = _delayed_robot(0.004, sensor, period_s=0.002)
    delayed.command_joint_velocities(_QDOT)
    for _ in range(50):
        delayed.step()
    assert replays_exactly(
        delayed, lambda i: delayed.command_joint_velocities(_QDOT * (1 if i % 20 < 10 else -1)),
        200)

