"""The e-stop scene: model, frames, home pose, and the latch pressed in end to end."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from sim import (
    ESTOP_HOME_Q_BY_SLOT,
    SLOT_PITCH_M,
    TOOL_LENGTH_NOMINAL_M,
    UR5E_FLANGE_SITE,
    EstopSceneParams,
    SimError,
    build_estop_model,
    nominal_frames,
)
from sim.estop_scene import HOME_HEIGHT_ABOVE_SLOT_M
from tests.sim.arm_in_scene import arm_in_scene
from tests.sim.cartesian_press import press_into_slot, snap_dip


def test_nominal_frames_place_five_slots_in_a_row() -> None:
    frames = nominal_frames(2)
    assert set(frames) == {"box", "slot", "slot_1", "slot_2", "slot_3", "slot_4", "slot_5"}
    assert np.allclose(frames["slot"][0], frames["slot_2"][0])
    for i in range(1, 5):
        step = frames[f"slot_{i + 1}"][0] - frames[f"slot_{i}"][0]
        assert np.allclose(step, [SLOT_PITCH_M, 0.0, 0.0])
    with pytest.raises(SimError, match="slots are 1, 2, 3, 4, 5"):
        nominal_frames(6)


@pytest.mark.parametrize("slot", [1, 2, 3, 4, 5])
def test_home_pose_points_the_tool_down_40_mm_above_the_slot(slot: int) -> None:
    model = build_estop_model(EstopSceneParams(slot=slot))
    data = mujoco.MjData(model)
    data.qpos[:6] = ESTOP_HOME_Q_BY_SLOT[slot]
    mujoco.mj_kinematics(model, data)
    flange = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, UR5E_FLANGE_SITE)
    tip = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "switch_tip")
    rot = data.site_xmat[flange].reshape(3, 3)
    assert np.allclose(rot, np.diag([1.0, -1.0, -1.0]), atol=1e-5)
    slot_p, _ = nominal_frames(slot)["slot"]
    expected_tip = slot_p + np.array([0.0, 0.0, HOME_HEIGHT_ABOVE_SLOT_M])
    assert np.allclose(data.site_xpos[tip], expected_tip, atol=1e-5)
    expected_flange = expected_tip + np.array([0.0, 0.0, TOOL_LENGTH_NOMINAL_M])
    assert np.allclose(data.site_xpos[flange], expected_flange, atol=1e-5)


def test_pressing_at_20_n_seats_and_snaps_with_a_sharp_fz_dip() -> None:
    robot, truth = arm_in_scene()
    log = press_into_slot(robot, truth, 3, TOOL_LENGTH_NOMINAL_M)
    assert log.final is not None
    assert log.final.seated and log.final.snapped and log.final.switch_in_slot == 3
    dip = snap_dip(log)
    assert dip.peak_n > 5.0  # Fz rose on the ramp
    assert dip.drop_n >= 8.0
    assert dip.duration_s <= 0.020
    assert log.max_contact_force_n < 60.0


@pytest.mark.parametrize(
    ("dx_m", "dy_m", "yaw_deg"),
    [(0.003, 0.003, 2.0), (-0.003, 0.003, -2.0), (0.003, -0.003, -2.0), (-0.003, -0.003, 2.0)],
)
def test_clearance_and_chamfers_admit_box_deviations(
    dx_m: float, dy_m: float, yaw_deg: float
) -> None:
    params = EstopSceneParams(box_dx_m=dx_m, box_dy_m=dy_m, box_yaw_rad=math.radians(yaw_deg))
    robot, truth = arm_in_scene(params)
    log = press_into_slot(robot, truth, 3, TOOL_LENGTH_NOMINAL_M)
    assert log.final is not None
    assert log.final.seated and log.final.snapped
    assert snap_dip(log).drop_n >= 8.0
    assert log.max_contact_force_n < 60.0
