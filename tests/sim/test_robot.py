"""MujocoRobot: protocol conventions, drive, F/T sign and frame, tare, noise, snapshots."""

from __future__ import annotations

import math
import pathlib

import mujoco
import numpy as np
import pytest

from runtime.robot import Robot, WritesReadings
from sim import (
    ESTOP_HOME_Q,
    TOOL_LENGTH_NOMINAL_M,
    UR5E_FLANGE_SITE,
    UR5E_FT_SITE,
    UR5E_JOINT_NAMES,
    FtSensorParams,
    MujocoRobot,
    SimDivergedError,
    SimError,
    nominal_frames,
)
from sim.estop_scene import SWITCH_GEOMS
from tests.sim.arm_in_scene import arm_in_scene, replays_exactly
from tests.sim.cartesian_press import press_at


def _robot(sensor: FtSensorParams | None = None, period_s: float = 0.001) -> MujocoRobot:
    return arm_in_scene(sensor=sensor, period_s=period_s)[0]


def test_robot_satisfies_the_runtime_protocol() -> None:
    assert isinstance(_robot(), Robot)


def test_the_robot_states_the_joint_ranges_its_references_are_kept_in() -> None:
    """joint_limits() is each joint's range from the model (the runtime keeps the joints
    inside it: runtime.joint_shaping); a run on MuJoCo therefore shapes its commands."""
    robot = _robot()
    lo, hi = robot.joint_limits()
    m = robot._m
    joints = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in robot._joint_names]
    assert np.array_equal(lo, [m.jnt_range[j][0] for j in joints])
    assert np.array_equal(hi, [m.jnt_range[j][1] for j in joints])
    lo[:] = 0.0  # a copy: the caller cannot move the robot's own bounds
    assert not np.array_equal(robot.joint_limits()[0], lo)


def test_tared_wrench_at_rest_is_zero() -> None:
    robot = _robot()
    for _ in range(200):
        robot.step()
    assert np.all(np.abs(robot.wrench()[:3]) < 0.02)
    assert np.all(np.abs(robot.wrench()[3:]) < 0.002)


def test_commanded_joint_velocity_moves_the_joint_at_that_speed() -> None:
    robot = _robot()
    for joint, speed in ((0, 0.2), (5, -0.8)):
        qdot = np.zeros(6)
        qdot[joint] = speed
        robot.command_joint_velocities(qdot)
        for _ in range(200):  # the servo's tracking lag settles
            robot.step()
        q0 = robot.joint_positions()[joint]
        for _ in range(300):
            robot.step()
        assert robot.joint_velocities()[joint] == pytest.approx(speed, rel=0.01)
        assert robot.joint_positions()[joint] - q0 == pytest.approx(0.3 * speed, rel=0.01)
        robot.stop()
        for _ in range(100):
            robot.step()


def test_commands_are_clamped_to_the_joint_speed_limit() -> None:
    robot = _robot()
    robot.command_joint_velocities(np.array([0.0, 0.0, 0.0, 0.0, 0.0, 10.0]))
    for _ in range(300):
        robot.step()
    assert robot.joint_velocities()[5] == pytest.approx(math.pi, rel=0.01)


def test_pressing_down_gives_fz_equal_to_the_contact_normal_force() -> None:
    robot, truth = arm_in_scene()
    sim = robot._sim  # the test reads the contacts directly
    m, d = sim.model, sim.data
    slot_p, _ = nominal_frames(3)["slot"]
    # Over the plate beside the slot (the switch spans y -26..-12 mm: solid plate).
    above = slot_p + np.array([0.0, -0.019, TOOL_LENGTH_NOMINAL_M + 0.004])
    press_at(robot, truth, above, np.diag([1.0, -1.0, -1.0]), 15.0, 1.5)
    robot.command_joint_velocities(np.zeros(6))  # hold the references: keep pressing
    for _ in range(300):
        robot.step()
    switch = {mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, g) for g in SWITCH_GEOMS}
    total_f = np.zeros(3)
    total_m = np.zeros(3)
    f6 = np.zeros(6)
    for c in range(d.ncon):
        con = d.contact[c]
        if con.geom1 not in switch and con.geom2 not in switch:
            continue
        mujoco.mj_contactForce(m, d, c, f6)
        f_world = con.frame.reshape(3, 3).T @ f6[:3]  # force on geom2
        if con.geom1 in switch:
            f_world = -f_world
        total_f += f_world
        total_m += np.cross(con.pos - robot.flange_position(), f_world)
    wrench = robot.wrench()
    assert total_f[2] > 10.0
    assert wrench[2] > 0.0
    assert wrench[2] == pytest.approx(total_f[2], rel=0.03)
    assert np.allclose(wrench[3:], total_m, atol=0.03 * abs(total_m).max() + 2e-3)


def test_substeps_advance_one_control_period() -> None:
    robot = _robot(period_s=0.004)
    robot.step()
    assert robot.control_period_s == pytest.approx(0.004)
    assert robot.time_s == pytest.approx(0.004)
    with pytest.raises(SimError, match="whole number of timesteps"):
        MujocoRobot(
            robot._sim, UR5E_JOINT_NAMES, UR5E_FLANGE_SITE, UR5E_FT_SITE, 0.0015, FtSensorParams()
        )


def test_noise_is_seeded_and_the_filter_reduces_it() -> None:
    spec = FtSensorParams(filter_window_s=0.010, noise_force_n=0.5, noise_torque_nm=0.02, seed=7)
    runs = []
    for _ in range(2):
        robot = _robot(spec)
        raw, filtered = [], []
        for _ in range(2000):
            robot.step()
            raw.append(robot.wrench_raw().copy())
            filtered.append(robot.wrench().copy())
        runs.append((np.array(raw), np.array(filtered)))
    assert np.array_equal(runs[0][0], runs[1][0])
    raw, filtered = runs[0]
    assert np.std(raw[:, 2]) == pytest.approx(0.5, rel=0.1)
    assert np.std(raw[:, 4]) == pytest.approx(0.02, rel=0.1)
    assert np.std(filtered[100:, 2]) == pytest.approx(0.5 / math.sqrt(10), rel=0.2)


def test_save_and_restore_resume_the_run_exactly() -> None:
    robot = _robot(FtSensorParams(noise_force_n=0.3, seed=3))
    qdot = np.array([0.05, -0.05, 0.05, 0.0, 0.0, 0.1])
    robot.command_joint_velocities(qdot)
    for _ in range(100):
        robot.step()
    assert replays_exactly(robot, lambda tick: None, 100)


def test_divergence_raises_and_sets_the_flag(
    tmp_path: pathlib.Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)  # MuJoCo appends its warning to ./MUJOCO_LOG.TXT
    robot = _robot()
    robot._sim.data.qvel[0] = math.nan
    with pytest.raises(SimDivergedError):
        robot.step()
    assert robot.diverged
    with pytest.raises(SimDivergedError):
        robot.step()
    robot.reset(ESTOP_HOME_Q)
    assert not robot.diverged


def test_unknown_names_list_the_valid_choices() -> None:
    sim = _robot()._sim  # a scene's model and data, to build a second robot on
    with pytest.raises(SimError, match=r"unknown site 'nope'; sites are .*flange"):
        MujocoRobot(sim, UR5E_JOINT_NAMES, "nope", UR5E_FT_SITE, 0.001, FtSensorParams())


def test_readings_written_into_the_callers_arrays_are_the_robots_own_bit_for_bit() -> None:
    """write_readings_into (runtime.robot.WritesReadings): the getters return the given
    arrays, and through steps, a snapshot's restore and a reset they hold exactly what a
    robot keeping its own arrays reads."""
    assert isinstance(_robot(), WritesReadings)
    spec = FtSensorParams(noise_force_n=0.3, noise_torque_nm=0.01, seed=3)
    own, given = _robot(spec), _robot(spec)
    frame = np.zeros(1 + 3 + 9 + 36 + 6)[1:]  # views at an odd offset, as a frame's parts
    p, r, j, w = frame[:3], frame[3:12].reshape(3, 3), frame[12:48].reshape(6, 6), frame[48:]
    given.write_readings_into(p, r, j, w)
    assert (given.flange_position() is p and given.flange_rotation() is r
            and given.flange_jacobian() is j and given.wrench() is w)
    qdot = np.array([0.05, -0.1, 0.08, 0.02, -0.03, 0.1])

    def same() -> bool:
        return all(np.array_equal(a, b) for a, b in (
            (p, own.flange_position()), (r, own.flange_rotation()),
            (j, own.flange_jacobian()), (w, own.wrench())))

    assert same()
    snapshot = own.save_state()
    for _ in range(300):
        for robot in (own, given):
            robot.command_joint_velocities(qdot)
            robot.step()
        assert same()
    own.restore_state(snapshot)
    given.restore_state(snapshot)
    assert same()
    own.reset(ESTOP_HOME_Q)
    given.reset(ESTOP_HOME_Q)
    assert same()
    with pytest.raises(ValueError, match=r"the filtered wrench needs shape \(6,\), not \(3,\)"):
        given.write_readings_into(np.zeros(3), r, j, np.zeros(3))
    assert given.flange_position() is p  # refused: nothing rebound
