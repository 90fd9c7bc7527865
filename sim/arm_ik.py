"""Home by inverse kinematics: the joint angles that put an arm's flange at the scene's start.

Damped least squares on MuJoCo's site Jacobian (``mj_jacSite``), from the model's own start
pose (its first keyframe, else ``qpos0``), each step clipped into the joints' ranges:

    dq = J^T (J J^T + lambda^2 I)^-1 e,   e = [p* - p; log(R* R^T)],

and, for a redundant arm, a pull towards the start pose in J's null space, so the extra
joints stay where the model put them. A target the arm cannot reach within its limits is an
:class:`UnreachableError` saying by how much (the residual of the best pose found).
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np
from numpy.typing import NDArray

from sim.errors import SimError

FloatArray = NDArray[np.float64]

POSITION_TOL_M = 1e-5
ANGLE_TOL_RAD = 1e-4
_DAMPING = 1e-2
_MAX_ITER = 400
_MAX_STEP_RAD = 0.2
_POSTURE_GAIN = 0.1


class UnreachableError(SimError):
    """The IK did not reach the target: ``position_error_m``, ``angle_error_rad`` left."""

    def __init__(self, what: str, position_error_m: float, angle_error_rad: float) -> None:
        self.position_error_m = position_error_m
        self.angle_error_rad = angle_error_rad
        super().__init__(
            f"{what} is out of the arm's reach within its joint limits: the closest pose "
            f"found misses it by {position_error_m * 1e3:.1f} mm and "
            f"{np.degrees(angle_error_rad):.1f} deg; give robot.home, or place the robot "
            "base nearer")


def start_pose(model: mujoco.MjModel) -> FloatArray:
    """The model's own start configuration: its first keyframe's qpos, else ``qpos0``."""
    return np.array(model.key_qpos[0] if model.nkey else model.qpos0, dtype=float)


def _rotation_error(target: FloatArray, current: FloatArray) -> FloatArray:
    """The rotation vector [rad] (world axes) that turns ``current`` into ``target``."""
    qt, qc, err = np.zeros(4), np.zeros(4), np.zeros(3)
    mujoco.mju_mat2Quat(qt, target.reshape(9))
    mujoco.mju_mat2Quat(qc, current.reshape(9))
    mujoco.mju_subQuat(err, qt, qc)  # in current's axes
    return current.reshape(3, 3) @ err


def solve_home(model: mujoco.MjModel, joints: Sequence[str], site: str,
               target_pos: FloatArray, target_rot: FloatArray,
               what: str = "the start pose") -> tuple[float, ...]:
    """Joint angles [rad] of ``joints`` that put ``site`` at ``target_pos`` [m] with
    rotation ``target_rot`` (3x3, world), found from the model's start pose."""
    data = mujoco.MjData(model)
    j_ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in joints]
    qadr = np.array([model.jnt_qposadr[j] for j in j_ids], dtype=np.intp)
    vadr = np.array([model.jnt_dofadr[j] for j in j_ids], dtype=np.intp)
    lo = np.array([model.jnt_range[j, 0] if model.jnt_limited[j] else -np.inf for j in j_ids])
    hi = np.array([model.jnt_range[j, 1] if model.jnt_limited[j] else np.inf for j in j_ids])
    s = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, site)
    data.qpos[:] = start_pose(model)
    q0 = data.qpos[qadr].copy()
    n = len(joints)
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    best = (np.inf, np.inf, np.inf, q0.copy())
    for _ in range(_MAX_ITER):
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        e = np.concatenate([target_pos - data.site_xpos[s],
                            _rotation_error(target_rot, data.site_xmat[s])])
        ep, er = float(np.linalg.norm(e[:3])), float(np.linalg.norm(e[3:]))
        score = ep + 0.1 * er  # 0.1 m per rad: a mm weighs like a 0.6 deg
        if score < best[0]:
            best = (score, ep, er, data.qpos[qadr].copy())
        if ep < POSITION_TOL_M and er < ANGLE_TOL_RAD:
            break
        mujoco.mj_jacSite(model, data, jacp, jacr, s)
        jac = np.vstack([jacp, jacr])[:, vadr]
        jjt = jac @ jac.T + _DAMPING**2 * np.eye(6)
        dq = jac.T @ np.linalg.solve(jjt, e)
        if n > 6:  # the redundant joints drift towards the start pose, unseen at the flange
            null = np.eye(n) - np.linalg.pinv(jac) @ jac
            dq += null @ (_POSTURE_GAIN * (q0 - data.qpos[qadr]))
        peak = float(np.max(np.abs(dq)))
        if peak > _MAX_STEP_RAD:
            dq *= _MAX_STEP_RAD / peak
        data.qpos[qadr] = np.clip(data.qpos[qadr] + dq, lo, hi)
    _, ep, er, q = best
    if ep >= 10 * POSITION_TOL_M or er >= 10 * ANGLE_TOL_RAD:
        raise UnreachableError(what, ep, er)
    return tuple(float(v) for v in q)
