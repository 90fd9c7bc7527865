"""The servo references stay inside the joint ranges (issue 10): no wind-up past a limit.

Before, ``MujocoRobot`` integrated its references without bound while MuJoCo clamps the
joint (and ``ctrl`` at ``ctrlrange``), so after pushing into a limit the arm sat there until
the commands had undone the whole excess.
"""

from __future__ import annotations

import numpy as np

from sim import ESTOP_HOME_Q_BY_SLOT, UR5E_JOINT_NAMES, EstopSceneParams, build_estop_model
from tests.sim.arm_in_scene import arm_in_scene


def test_a_reference_driven_into_a_limit_stops_there_and_comes_back_at_once() -> None:
    model = build_estop_model(EstopSceneParams())
    home = ESTOP_HOME_Q_BY_SLOT[3]
    wrist = model.joint(UR5E_JOINT_NAMES[5]).id
    hi = home[5] + 0.05
    model.jnt_range[wrist] = (home[5] - 0.05, hi)
    robot = arm_in_scene(model)[0]  # reset at slot 3's home
    push = np.zeros(6)
    push[5] = 0.5  # rad/s: 0.25 rad over the 0.5 s, five times the room to the limit
    robot.command_joint_velocities(push)
    for _ in range(500):
        robot.step()
    assert robot.servo_references[5] == hi
    robot.command_joint_velocities(-push)
    for _ in range(20):
        robot.step()
    # Back by 20 ms x 0.5 rad/s at once, not after undoing 0.2 rad of excess.
    assert abs(robot.servo_references[5] - (hi - 0.01)) < 1e-9


def test_skipping_the_clamp_far_from_the_bounds_gives_the_clamps_references() -> None:
    """The clamp runs only when a reference may have reached a bound (its room counted
    down by the most a step can move it): commands that drive a joint into a narrow range
    and back, at up to the speed limit, leave the references bitwise as a clamp at every
    step does."""
    model = build_estop_model(EstopSceneParams())
    home = ESTOP_HOME_Q_BY_SLOT[3]
    wrist = model.joint(UR5E_JOINT_NAMES[5]).id
    model.jnt_range[wrist] = (home[5] - 0.02, home[5] + 0.02)
    skipping, clamping = arm_in_scene(model)[0], arm_in_scene(model)[0]
    rng = np.random.default_rng(5)
    looked = 0
    for i in range(400):
        qdot = rng.uniform(-1.0, 1.0, 6) * (3.0 if i % 50 < 25 else 0.2)
        skipping.command_joint_velocities(qdot)
        clamping.command_joint_velocities(qdot)
        clamping._ref_room = -1.0  # the clamp at every step
        looked += skipping._ref_room < skipping._ref_step_max
        skipping.step()
        clamping.step()
        assert skipping.servo_references.tobytes() == clamping.servo_references.tobytes()
    assert 0 < looked < 400  # the clamp ran at some steps and was skipped at others
