"""SimTruth on a scripted insertion: not in a slot, in the slot, then seated and latched."""

from __future__ import annotations

from sim import (
    TOOL_LENGTH_NOMINAL_M,
    EstopSceneParams,
)
from tests.sim.arm_in_scene import arm_in_scene
from tests.sim.cartesian_press import press_into_slot


def test_truth_follows_a_scripted_insertion() -> None:
    params = EstopSceneParams(box_dx_m=0.001, box_yaw_rad=0.01, z_u_m=0.001)
    robot, truth = arm_in_scene(params, 3)
    before = truth.snapshot()
    assert before.switch_in_slot is None
    assert not before.seated and not before.snapped
    assert before.max_contact_force_n == 0.0
    assert abs(before.z_u_true_m - 0.001) < 1e-12
    log = press_into_slot(robot, truth, 3, TOOL_LENGTH_NOMINAL_M + params.z_u_m)
    after = log.final
    assert after is not None
    assert after.switch_in_slot == 3
    assert after.seated and after.snapped
    assert abs(after.hook_angle_rad) < 0.01
    assert abs(after.switch_bottom_in_slot_m[2] + 0.026) < 0.001
    assert abs(after.box_yaw_rad - 0.01) < 1e-12
    assert abs(after.box_position_m[0] - 0.451) < 1e-12


def test_pushing_stops_part_way_is_in_the_slot_but_not_snapped() -> None:
    robot, truth = arm_in_scene(EstopSceneParams(), 3)
    # 5 N is below the ~8 N the ramp needs: the ridge stalls part way up the hook.
    log = press_into_slot(robot, truth, 3, TOOL_LENGTH_NOMINAL_M, force_n=5.0, duration_s=4.0)
    snap = log.final
    assert snap is not None
    assert snap.switch_in_slot == 3
    assert not snap.seated and not snap.snapped
    assert snap.hook_angle_rad > 0.005


def test_truth_names_the_slot_the_switch_went_into() -> None:
    robot, truth = arm_in_scene(EstopSceneParams(slot=3), 2)
    log = press_into_slot(robot, truth, 2, TOOL_LENGTH_NOMINAL_M)
    assert log.final is not None
    assert log.final.switch_in_slot == 2
    assert log.final.seated and log.final.snapped
