"""A test-only Cartesian controller: align the switch over the true slot and press it in.

It knows the true slot pose (a test may; the runtime never does). Joint velocities come
from damped least squares on the robot's flange Jacobian; x, y and rotation are position
controlled, world z force controlled.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sim.robot import MujocoRobot
from sim.truth import SimTruth, TruthSnapshot

DLS_LAMBDA = 1e-4
POSITION_GAIN_1_S = 10.0
FORCE_GAIN_M_S_N = 0.002
MAX_PRESS_SPEED_M_S = 0.020


@dataclass
class PressLog:
    """Per-tick record of a press: time [s], filtered and raw Fz [N], truth snapshots."""

    time_s: list[float] = field(default_factory=list)
    fz_n: list[float] = field(default_factory=list)
    fz_raw_n: list[float] = field(default_factory=list)
    max_contact_force_n: float = 0.0
    snap_time_s: float | None = None
    final: TruthSnapshot | None = None


def _rotation_error(r: np.ndarray, r_des: np.ndarray) -> np.ndarray:
    return 0.5 * (
        np.cross(r[:, 0], r_des[:, 0])
        + np.cross(r[:, 1], r_des[:, 1])
        + np.cross(r[:, 2], r_des[:, 2])
    )


def press_into_slot(
    robot: MujocoRobot,
    truth: SimTruth,
    slot: int,
    tool_length_m: float,
    force_n: float = 20.0,
    align_height_m: float = 0.008,
    duration_s: float = 4.0,
) -> PressLog:
    """Align ``align_height_m`` above the true slot, then press at ``force_n`` [N]."""
    slot_p, slot_r = truth.true_slot_frame(slot)
    r_des = slot_r @ np.diag([1.0, -1.0, -1.0])
    above = slot_p + np.array([0.0, 0.0, tool_length_m + align_height_m])
    return press_at(robot, truth, above, r_des, force_n, duration_s)


def press_at(
    robot: MujocoRobot,
    truth: SimTruth,
    above: np.ndarray,
    r_des: np.ndarray,
    force_n: float,
    duration_s: float,
) -> PressLog:
    """Hold x, y and rotation at the flange pose (``above`` [m], ``r_des``) and, after an
    alignment phase of 0.5 s, drive world z to a contact force ``force_n`` [N]."""
    log = PressLog()
    twist = np.zeros(6)
    n_ticks = round(duration_s / robot.control_period_s)
    align_ticks = round(0.5 / robot.control_period_s)
    settled_after_snap = 0
    for tick in range(n_ticks):
        p = robot.flange_position()
        twist[:3] = POSITION_GAIN_1_S * (above - p)
        twist[3:] = POSITION_GAIN_1_S * _rotation_error(robot.flange_rotation(), r_des)
        if tick >= align_ticks:
            fz = robot.wrench()[2]
            twist[2] = -np.clip(
                FORCE_GAIN_M_S_N * (force_n - fz), -MAX_PRESS_SPEED_M_S, MAX_PRESS_SPEED_M_S
            )
        jac = robot.flange_jacobian()
        qdot = jac.T @ np.linalg.solve(jac @ jac.T + DLS_LAMBDA * np.eye(6), twist)
        robot.command_joint_velocities(qdot)
        robot.step()
        snap = truth.snapshot()
        log.time_s.append(robot.time_s)
        log.fz_n.append(float(robot.wrench()[2]))
        log.fz_raw_n.append(float(robot.wrench_raw()[2]))
        log.max_contact_force_n = max(log.max_contact_force_n, snap.max_contact_force_n)
        if snap.snapped and log.snap_time_s is None:
            log.snap_time_s = robot.time_s
        if snap.snapped and snap.seated:
            settled_after_snap += 1
            if settled_after_snap > 300:
                break
    log.final = truth.snapshot()
    return log


@dataclass(frozen=True)
class SnapDip:
    """The snap seen in filtered Fz: peak before the truth's snap, trough after it."""

    peak_n: float
    trough_n: float
    duration_s: float

    @property
    def drop_n(self) -> float:
        return self.peak_n - self.trough_n


def snap_dip(log: PressLog, lookback_s: float = 0.030, within_s: float = 0.020) -> SnapDip:
    """Largest Fz peak in ``lookback_s`` [s] before the snap, lowest Fz ``within_s`` after."""
    assert log.snap_time_s is not None
    t = np.asarray(log.time_s)
    fz = np.asarray(log.fz_n)
    i_snap = int(np.searchsorted(t, log.snap_time_s))
    lo = int(np.searchsorted(t, log.snap_time_s - lookback_s))
    i_peak = lo + int(np.argmax(fz[lo : i_snap + 1]))
    hi = int(np.searchsorted(t, t[i_peak] + within_s))
    i_trough = i_peak + int(np.argmin(fz[i_peak : hi + 1]))
    return SnapDip(float(fz[i_peak]), float(fz[i_trough]), float(t[i_trough] - t[i_peak]))
