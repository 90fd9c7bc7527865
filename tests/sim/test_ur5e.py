"""The UR5e-class model: it compiles, and its flange matches the published DH table."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from sim.ur5e import (
    UR5E_DH,
    UR5E_FLANGE_SITE,
    UR5E_JOINT_NAMES,
    build_ur5e_model,
)

CONFIGS = [
    (0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    (0.3, -1.2, 1.5, -1.9, -1.57, 0.4),
    (-1.0, -0.5, -1.0, 0.7, 1.2, -2.5),
    (2.5, -2.0, 2.4, 3.0, -0.3, 6.0),
    (-3.0, 1.0, 0.2, -0.4, 2.9, 1.0),
    (0.7, -1.57, 1.57, -1.57, -1.57, 0.0),
    (1.1, 0.9, -2.2, 1.3, 0.5, -1.0),
]


def dh_forward(q: tuple[float, ...]) -> np.ndarray:
    """Standard DH: T = prod Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)."""
    t = np.eye(4)
    for qi, row in zip(q, UR5E_DH, strict=True):
        ct, st = math.cos(qi), math.sin(qi)
        ca, sa = math.cos(row.alpha_rad), math.sin(row.alpha_rad)
        t = t @ np.array(
            [
                [ct, -st * ca, st * sa, row.a_m * ct],
                [st, ct * ca, -ct * sa, row.a_m * st],
                [0.0, sa, ca, row.d_m],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )
    return t


def test_model_compiles_with_named_joints_servos_and_sensors() -> None:
    model = build_ur5e_model()
    for name in UR5E_JOINT_NAMES:
        assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name) >= 0
        assert mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name) >= 0
    assert model.nsensordata == 6
    assert np.allclose(model.jnt_range, [[-2 * math.pi, 2 * math.pi]] * 6)


def test_arm_links_do_not_collide_with_each_other() -> None:
    model = build_ur5e_model()
    for i in range(model.ngeom):
        for j in range(model.ngeom):
            pair = (model.geom_contype[i] & model.geom_conaffinity[j]) or (
                model.geom_contype[j] & model.geom_conaffinity[i]
            )
            assert not pair


@pytest.mark.parametrize("q", CONFIGS)
def test_flange_site_equals_dh_forward_kinematics(q: tuple[float, ...]) -> None:
    model = build_ur5e_model()
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_kinematics(model, data)
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, UR5E_FLANGE_SITE)
    expected = dh_forward(q)
    position_error_m = np.linalg.norm(data.site_xpos[site] - expected[:3, 3])
    r_err = data.site_xmat[site].reshape(3, 3).T @ expected[:3, :3]
    angle_error_rad = math.acos(min(1.0, (np.trace(r_err) - 1.0) / 2.0))
    assert position_error_m < 1e-4
    assert math.degrees(angle_error_rad) < 0.01
