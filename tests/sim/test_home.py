"""home: the drive's figures at home and the tool-contact check before the tare."""

from __future__ import annotations

import mujoco
import pytest

from sim import ESTOP_HOME_Q, UR5E_JOINT_NAMES
from sim.arm_drive import bandwidth_hz, impedance_gains
from sim.estop_scene import BOX_BODY, TOOL_BODY
from sim.home import drive_at_home, tool_in_contact
from tests.sim.arm_in_scene import bare_arm

_BLOCKS = """<mujoco>
<worldbody>
<geom name="floor" type="plane" size="1 1 0.01"/>
<body name="tool" pos="0 0 {z}"><freejoint/><geom type="box" size="0.05 0.05 0.05"/>
  <body name="part" pos="0 0 -0.1"><geom type="box" size="0.02 0.02 0.02"/></body>
</body>
<body name="other" pos="1 1 0.0"><freejoint/><geom type="box" size="0.05 0.05 0.05"/></body>
</worldbody>
</mujoco>"""


def _contacts(z_m: float) -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_string(_BLOCKS.format(z=z_m))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


def test_a_contact_of_the_tool_or_a_body_below_it_counts() -> None:
    model, data = _contacts(0.3)  # in the air; only "other" lies on the floor
    tool, other = (mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, b) for b in
                   ("tool", "other"))
    assert not tool_in_contact(model, data, tool)
    assert tool_in_contact(model, data, other)
    model, data = _contacts(0.11)  # the part below the tool touches the floor
    assert tool_in_contact(model, data, tool)


def test_the_built_in_arm_at_home_touches_nothing_and_has_servo_gains() -> None:
    sim, _, dofs, flange = bare_arm(ESTOP_HOME_Q)
    m, d = sim.model, sim.data
    assert not tool_in_contact(m, d, sim.id_of(mujoco.mjtObj.mjOBJ_BODY, TOOL_BODY))
    assert not tool_in_contact(m, d, sim.id_of(mujoco.mjtObj.mjOBJ_BODY, BOX_BODY))
    kp = [1000.0] * 6
    servo = drive_at_home(m, d, flange, list(UR5E_JOINT_NAMES), "servo", kp, dofs, 0.001)
    assert 1.0 < servo.flange_mass_kg < 20.0
    assert (servo.bandwidth_hz, servo.w2, servo.kd) == (0.0, 0.0, 0.0)
    assert [g.kp for g in servo.gains] == kp and [g.joint for g in servo.gains] == list(
        UR5E_JOINT_NAMES)
    impedance = drive_at_home(m, d, flange, list(UR5E_JOINT_NAMES), "impedance", kp, dofs,
                              0.001)
    assert impedance.bandwidth_hz == bandwidth_hz(servo.flange_mass_kg)
    assert (impedance.w2, impedance.kd) == impedance_gains(impedance.bandwidth_hz)
    assert [g.kp for g in impedance.gains] == pytest.approx(
        [impedance.w2 * g.inertia for g in impedance.gains])
