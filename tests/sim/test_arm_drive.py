"""arm_drive: which way joints are driven, and the impedance's torque against M and bias."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim import SimError
from sim.arm_drive import ImpedanceDrive, joint_drive

_TWO_LINKS = """<mujoco>
<option timestep="0.001"/>
<worldbody>
<body name="l1" pos="0 0 0.5"><joint name="j1" type="hinge" axis="0 1 0" armature="0.01"/>
  <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02" mass="1"/>
  <body name="l2" pos="0.3 0 0"><joint name="j2" type="hinge" axis="0 1 0" armature="0.01"/>
    <geom type="capsule" fromto="0 0 0 0.2 0 0" size="0.02" mass="0.5"/>
  </body>
</body>
</worldbody>
<actuator>{actuators}</actuator>
</mujoco>"""


def _model(actuators: str = "") -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_string(_TWO_LINKS.format(actuators=actuators))
    return model, mujoco.MjData(model)


def test_the_joints_are_driven_all_one_way() -> None:
    model, _ = _model('<position joint="j1" kp="10"/><position joint="j2" kp="10"/>')
    assert joint_drive(model, [0, 1])[0] == "servo"
    model, _ = _model('<motor joint="j1"/>')
    kind, actuations = joint_drive(model, [0, 1])
    assert kind == "impedance" and [a.kind for a in actuations] == ["motor", "none"]
    model, _ = _model('<position joint="j1" kp="10"/>')
    with pytest.raises(SimError, match="either all by position servos or all by torque"):
        joint_drive(model, [0, 1])


def _drive(limit_nm: float, q_ref: np.ndarray) -> tuple[ImpedanceDrive, mujoco.MjModel,
                                                        mujoco.MjData]:
    model, data = _model()
    data.qpos[:] = [0.3, -0.4]
    data.qvel[:] = [0.5, -0.2]
    mujoco.mj_forward(model, data)
    adr = np.array([0, 1], dtype=np.intp)
    drive = ImpedanceDrive(model, data, adr, adr, q_ref, [limit_nm] * 2, 0.001)
    drive.w2, drive.kd = 400.0, 40.0
    return drive, model, data


def test_the_torque_is_m_times_the_gains_plus_the_bias() -> None:
    """tau = M (w2 (q_ref - q) + kd (dq / dt - qd)) + qfrc_bias, into qfrc_applied."""
    q_ref = np.array([0.32, -0.41])
    drive, model, data = _drive(np.inf, q_ref)
    dq = np.array([0.0004, -0.0001])
    drive.torque(dq)
    full = np.zeros((2, 2))
    mujoco.mj_fullM(model, data, full)
    acc = 400.0 * (q_ref - data.qpos) + 40.0 * (dq / 0.001 - data.qvel)
    expected = full @ acc + data.qfrc_bias
    assert data.qfrc_applied == pytest.approx(expected, rel=1e-12)
    q_ref[0] += 0.01  # the references are the robot's array, read at every step
    drive.torque(dq)
    assert data.qfrc_applied[0] > expected[0]


def test_the_torque_is_clipped_at_the_limit() -> None:
    q_ref = np.array([1.0, -1.0])
    drive, model, data = _drive(0.05, q_ref)
    drive.torque(np.zeros(2))
    full = np.zeros((2, 2))
    mujoco.mj_fullM(model, data, full)
    free = full @ (400.0 * (q_ref - data.qpos) - 40.0 * data.qvel) + data.qfrc_bias
    assert np.all(np.abs(free) > 0.05)
    assert data.qfrc_applied.tolist() == (0.05 * np.sign(free)).tolist()
