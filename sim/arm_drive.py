"""How snapfit drives an arm's joints: the file's position servos, or its own impedance.

An arm file comes with one of three kinds of actuation per joint:

- a **position servo** (``<position>``, or ``<general>`` with a position bias, gear 1):
  used as it is; the robot writes joint references into its ``ctrl``;
- a **torque motor** (``<motor>``: fixed gain, no bias) or **no actuator** (a URDF file):
  snapfit drives the joint itself with a joint-space impedance at the physics rate,

      tau = M(q) (w^2 (q_ref - q) + 2 zeta w (qd_ref - qd)) + qfrc_bias,

  MuJoCo's joint-space inertia ``M`` (armature included) and bias forces (gravity,
  Coriolis, centrifugal: ``qfrc_bias``) from the last physics step. Scaling the gains by
  ``M`` gives every joint the same bandwidth ``w`` whatever its inertia (a computed-torque
  law); the torque is clipped at the motor's ``ctrlrange`` times its gear, or the joint's
  ``actuatorfrcrange``. The bandwidth is chosen per arm from its inertia: the flange then
  has the stiffness ``K = m w^2`` along the tool axis, ``m`` the arm's effective mass there
  at home with the tool (:mod:`sim.effective_mass`), so ``w = sqrt(K / m)`` with ``K`` =
  :data:`IMPEDANCE_FLANGE_STIFFNESS_N_M`: a light arm gets a high bandwidth, a heavy one a
  low one, and both press and yield like the same cell.

:func:`stability_problems` checks, before a run, that each joint's gain can be integrated
at the physics step: a gain ``kp`` [N m/rad] on a joint of inertia ``I`` [kg m^2] (its
diagonal of ``M`` at home, armature included) rings at ``w = sqrt(kp / I)``; explicit
integration at step ``dt`` is stable below ``w dt = 2`` and we ask ``w dt <=``
:data:`MAX_OMEGA_DT` (kp <= I / dt^2), a factor-of-two margin.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import mujoco
import numpy as np
from numpy.typing import NDArray

from sim.errors import SimError

FloatArray = NDArray[np.float64]

IMPEDANCE_FLANGE_STIFFNESS_N_M = 1e5
"""The flange stiffness [N/m] along the tool axis the impedance's bandwidth is chosen for
(the built-in arm's servos give ~5e4 N/m). Measured on the e-stop task (20 seeds each, one
bandwidth for all arms): robosuite's UR5e (2 kg at the flange) needed ~30 Hz (16 Hz: 4/20,
the latch's snap too small to see; 40 Hz: 14/20, raw-force stops), while robosuite's iiwa
(7 kg) needed ~16 Hz (30 Hz: 0/20, impacts of 160-190 N): both about 8e4 to 1e5 N/m. With
8e4 N/m: UR5e 18/20, iiwa 20/20; with 1e5 N/m: 20/20 and 20/20 (true peak contact force up
to 73 N against 33 N and 66 N at 8e4)."""

MAX_BANDWIDTH_HZ = 80.0
"""The highest bandwidth [Hz] the impedance is given (w dt = 0.5 at 1 ms steps)."""

IMPEDANCE_DAMPING_RATIO = 1.0
"""The impedance's damping ratio zeta: critically damped, no overshoot into a contact."""

IMPEDANCE_MAX_JOINT_ACCEL_RAD_S2 = 20.0
"""How fast [rad/s^2] a joint's velocity command may grow under snapfit's impedance drive
(slowing down is never limited), as a torque-controlled arm's interface bounds the commanded
acceleration. Without it a position move entered in contact (the e-stop task's
``tilt_back``: the wrist's command steps from 0 to the 60 deg/s joint speed limit in one
tick) drove the switch corner into the box top at once: robosuite's iiwa (7 kg at the
flange) peaked at 52-69 N of true contact force there (20 seeds, one raw-force stop); with
20 rad/s^2 up to 69 N (the push's); with 5 rad/s^2 the largest was 67 N, in the push,
and every seed succeeded (docs/impact.md)."""

MAX_OMEGA_DT = 1.0
"""The largest ``sqrt(kp / I) * dt`` a joint gain may reach (explicit integration is stable
below 2)."""

DriveKind = Literal["servo", "impedance"]


@dataclass(frozen=True)
class JointActuation:
    """What one joint has: ``kind`` ``"servo"`` (position servo ``actuator``), ``"motor"``
    (torque motor ``actuator``) or ``"none"``; ``kp`` [N m/rad] of a servo (0 otherwise);
    ``torque_limit_nm`` [N m] of a motor or the joint's force range (inf: none);
    ``problem``: why the actuator is neither (None when it is one of them)."""

    kind: Literal["servo", "motor", "none"]
    actuator: int
    kp: float
    torque_limit_nm: float
    problem: str | None = None


def actuation_of(model: mujoco.MjModel, joint: int) -> JointActuation:
    """The first joint-transmission actuator on ``joint`` and what it is."""
    limit = math.inf
    if model.jnt_actfrclimited[joint]:
        limit = float(np.max(np.abs(model.jnt_actfrcrange[joint])))
    for a in range(model.nu):
        if (int(model.actuator_trntype[a]) == int(mujoco.mjtTrn.mjTRN_JOINT)
                and model.actuator_trnid[a, 0] == joint):
            break
    else:
        return JointActuation("none", -1, 0.0, limit)
    kp = float(model.actuator_gainprm[a, 0])
    fixed = int(model.actuator_gaintype[a]) == int(mujoco.mjtGain.mjGAIN_FIXED)
    no_dyn = int(model.actuator_dyntype[a]) == int(mujoco.mjtDyn.mjDYN_NONE)
    bias = int(model.actuator_biastype[a])
    gear = float(model.actuator_gear[a, 0])
    if (fixed and no_dyn and bias == int(mujoco.mjtBias.mjBIAS_NONE)
            and not np.any(model.actuator_gear[a, 1:] != 0.0)):
        if model.actuator_ctrllimited[a]:
            limit = min(limit, float(np.max(np.abs(model.actuator_ctrlrange[a]))) * abs(gear))
        if model.actuator_forcelimited[a]:
            limit = min(limit, float(np.max(np.abs(model.actuator_forcerange[a]))))
        return JointActuation("motor", a, 0.0, limit)
    is_position = (
        fixed and bias == int(mujoco.mjtBias.mjBIAS_AFFINE)
        and int(model.actuator_dyntype[a]) != int(mujoco.mjtDyn.mjDYN_INTEGRATOR)
        and kp > 0.0 and model.actuator_biasprm[a, 0] == 0.0
        and abs(model.actuator_biasprm[a, 1] + kp) <= 1e-12 * kp)
    if not is_position:
        return JointActuation("servo", a, kp, limit,
                              problem="is not a position servo or a torque motor")
    if gear != 1.0 or np.any(model.actuator_gear[a, 1:] != 0.0):
        return JointActuation("servo", a, kp, limit, problem=f"has gear {gear:g}")
    return JointActuation("servo", a, kp, limit)


def joint_drive(model: mujoco.MjModel, joints: list[int]
                ) -> tuple[DriveKind, list[JointActuation]]:
    """How ``joints`` (ids) are driven, and each one's actuation; :class:`SimError` for a mix
    of servos and torque, or an actuator that is neither."""
    actuations = [actuation_of(model, j) for j in joints]
    kind = drive_kind(actuations)
    if kind is None or any(a.problem is not None for a in actuations):
        raise SimError("the joints are driven either all by position servos or all by "
                       "torque (motors or no actuators)")
    return kind, actuations


def drive_kind(actuations: list[JointActuation]) -> DriveKind | None:
    """``"servo"`` if every joint has a position servo, ``"impedance"`` if none has; None
    for a mix (the robot drives all joints one way)."""
    servos = sum(1 for a in actuations if a.kind == "servo")
    if servos == len(actuations):
        return "servo"
    return "impedance" if servos == 0 else None


def bandwidth_hz(flange_mass_kg: float,
                 stiffness_n_m: float = IMPEDANCE_FLANGE_STIFFNESS_N_M) -> float:
    """The impedance's bandwidth [Hz] for an arm of effective mass ``flange_mass_kg`` [kg]
    at the flange: ``sqrt(K / m) / 2 pi``, at most :data:`MAX_BANDWIDTH_HZ`."""
    return min(math.sqrt(stiffness_n_m / flange_mass_kg) / (2.0 * math.pi), MAX_BANDWIDTH_HZ)


def impedance_gains(bandwidth: float, damping_ratio: float = IMPEDANCE_DAMPING_RATIO
                    ) -> tuple[float, float]:
    """``(w^2 [1/s^2], 2 zeta w [1/s])`` for ``bandwidth`` [Hz]: the acceleration gains the
    impedance scales by M."""
    w = 2.0 * math.pi * bandwidth
    return w * w, 2.0 * damping_ratio * w


def joint_inertias(model: mujoco.MjModel, data: mujoco.MjData, dofs: NDArray[np.intp]
                   ) -> FloatArray:
    """The diagonal of ``M`` [kg m^2] (armature included) at the data's pose, at ``dofs``."""
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    return np.array([full[v, v] for v in dofs])


@dataclass(frozen=True)
class GainReport:
    """One joint's effective gain: ``kp`` [N m/rad], ``inertia`` [kg m^2], ``bound`` [N m/rad]
    (``inertia / dt^2 * MAX_OMEGA_DT^2``), ``omega_dt`` (sqrt(kp / I) dt)."""

    joint: str
    kp: float
    inertia: float
    bound: float
    omega_dt: float

    @property
    def stable(self) -> bool:
        return self.kp <= self.bound


def gain_reports(names: list[str], kind: DriveKind, servo_kp: list[float],
                 inertias: FloatArray, dt: float, w2: float = 0.0) -> list[GainReport]:
    """The effective gain of every joint against the physics step ``dt`` [s]: a servo's
    ``kp``, or the impedance's ``w2 I`` (``w2`` [1/s^2])."""
    out = []
    for name, kp_servo, inertia in zip(names, servo_kp, inertias, strict=True):
        kp = kp_servo if kind == "servo" else w2 * float(inertia)
        bound = float(inertia) * (MAX_OMEGA_DT / dt) ** 2
        omega_dt = math.sqrt(kp / inertia) * dt if inertia > 0 else math.inf
        out.append(GainReport(name, kp, float(inertia), bound, omega_dt))
    return out


def stability_problems(reports: list[GainReport], dt: float) -> list[str]:
    """A sentence per joint whose gain the step ``dt`` cannot integrate, with the fix."""
    out = []
    for r in reports:
        if r.stable:
            continue
        armature = r.kp * (dt / MAX_OMEGA_DT) ** 2 - r.inertia
        out.append(
            f"joint '{r.joint}': gain {r.kp:.4g} N m/rad on {r.inertia:.3g} kg m^2 rings at "
            f"w dt = {r.omega_dt:.2f} with {dt * 1e3:g} ms steps, above {MAX_OMEGA_DT:g} "
            f"(bound: kp <= I / dt^2 = {r.bound:.4g} N m/rad); lower kp to at most "
            f"{r.bound:.4g} or add armature=\"{armature:.3g}\" to the joint")
    return out


class ImpedanceDrive:
    """The impedance's joint torques (the module doc's law), written into ``qfrc_applied``
    every physics step by :meth:`torque`.

    ``qadr``, ``vadr``: the driven joints' ``qpos`` and dof addresses. ``q_ref``: the
    robot's servo references [rad], the array itself (read at every step, never copied).
    ``torque_limit_nm`` [N m]: per joint (inf: none). ``dt`` [s]: the physics step. The
    gains ``w2`` [1/s^2] and ``kd`` [1/s] (:func:`impedance_gains`) are 0 until the robot
    sets them at reset, from the arm at home. Nothing allocates per step.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, qadr: NDArray[np.intp],
                 vadr: NDArray[np.intp], q_ref: FloatArray, torque_limit_nm: list[float],
                 dt: float) -> None:
        n = len(qadr)
        self._m, self._d = model, data
        self._qadr, self._vadr = qadr, vadr
        self._q_ref = q_ref
        self._dt = dt
        self._torque_limit = np.array(torque_limit_nm)
        self.w2, self.kd = 0.0, 0.0
        self._acc = np.zeros(n)
        self._acc_d = np.zeros(n)
        self._acc_full = np.zeros(model.nv)
        self._tau_full = np.zeros(model.nv)
        self._tau = np.zeros(n)
        self._bias_arm = np.zeros(n)
        self._q_now = np.zeros(n)
        self._qd_now = np.zeros(n)
        self._qpos, self._qvel = data.qpos, data.qvel  # MjData's arrays never move

    def torque(self, dq: FloatArray) -> None:
        """The joint torques into ``qfrc_applied``: M and ``qfrc_bias`` are those of the last
        step, ``dq`` [rad] this step's reference change."""
        m, d = self._m, self._d
        self._qpos.take(self._qadr, out=self._q_now)
        self._qvel.take(self._vadr, out=self._qd_now)
        acc, acc_d = self._acc, self._acc_d
        np.subtract(self._q_ref, self._q_now, out=acc)
        acc *= self.w2
        np.multiply(dq, 1.0 / self._dt, out=acc_d)
        acc_d -= self._qd_now
        acc_d *= self.kd
        acc += acc_d
        self._acc_full[self._vadr] = acc
        mujoco.mj_mulM(m, d, self._tau_full, self._acc_full)
        tau = self._tau
        self._tau_full.take(self._vadr, out=tau)
        d.qfrc_bias.take(self._vadr, out=self._bias_arm)
        tau += self._bias_arm
        np.maximum(tau, -self._torque_limit, out=tau)
        np.minimum(tau, self._torque_limit, out=tau)
        d.qfrc_applied[self._vadr] = tau
