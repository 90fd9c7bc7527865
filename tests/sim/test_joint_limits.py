"""joint_limits: the references' bounds, their room, and the most a step moves them."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from sim.arm_drive import actuation_of
from sim.joint_limits import reference_bounds, reference_room, reference_step_max

_ARM = """<mujoco>
<compiler angle="radian"/>
<worldbody>
<body name="a"><joint name="limited" type="hinge" range="-1 2"/>
  <geom type="sphere" size="0.01" mass="1"/>
  <body name="b"><joint name="free" type="hinge"/><geom type="sphere" size="0.01" mass="1"/>
    <body name="c"><joint name="narrowed" type="hinge" range="-3 3"/>
      <geom type="sphere" size="0.01" mass="1"/>
    </body>
  </body>
</body>
</worldbody>
<actuator>
  <position joint="limited" kp="10"/>
  <position joint="free" kp="10"/>
  <position joint="narrowed" kp="10" ctrlrange="-0.5 4"/>
</actuator>
</mujoco>"""


def test_the_bounds_are_the_range_narrowed_to_the_servos_ctrlrange() -> None:
    model = mujoco.MjModel.from_xml_string(_ARM)
    joints = [0, 1, 2]
    lo, hi = reference_bounds(model, joints, [actuation_of(model, j) for j in joints])
    assert lo.tolist() == [-1.0, -math.inf, -0.5]
    assert hi.tolist() == [2.0, math.inf, 3.0]


def test_the_room_is_the_nearest_bound_and_a_nan_counts_none() -> None:
    lo, hi = [-1.0, -math.inf, -0.5], [2.0, math.inf, 3.0]
    assert reference_room(np.array([1.5, 100.0, 0.0]), lo, hi) == pytest.approx(0.5)
    assert reference_room(np.array([0.0, 0.0, -0.5]), lo, hi) == 0.0
    assert reference_room(np.array([math.nan, 0.0, 0.0]), lo, hi) == pytest.approx(0.5)
    assert reference_room(np.array([0.0, 0.0]), [-math.inf] * 2, [math.inf] * 2) == math.inf


def test_a_step_moves_a_reference_at_most_the_fastest_commands_way() -> None:
    """The speed limit's step with slack; a snapshot's faster command raises it."""
    dt = 0.001
    base = reference_step_max(math.pi, dt)
    assert math.pi * dt < base < math.pi * dt * 1.00001
    assert reference_step_max(math.pi, dt, np.zeros(6), np.zeros((0, 6))) == base
    faster = reference_step_max(math.pi, dt, np.array([0.0, -5.0]), np.array([[1.0, 4.0]]))
    assert faster == reference_step_max(5.0, dt)
