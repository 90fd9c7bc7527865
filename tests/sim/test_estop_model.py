"""The e-stop scene's MuJoCo model: pinned options and contacts, collision bits, and each
episode's true deviations."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim import (
    TOOL_LENGTH_NOMINAL_M,
    EstopSceneParams,
    MujocoSim,
    SimError,
    SimTruth,
    build_estop_model,
    nominal_frames,
)
from sim.estop_scene import SEAT_SOLREF_S, SWITCH_GEOMS, hook_joint_name


def test_contact_options_and_collision_flags_are_pinned() -> None:
    model = build_estop_model(EstopSceneParams())
    assert model.opt.timestep == 0.001
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert model.opt.impratio == 10.0
    assert not model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_MULTICCD
    assert not model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_NATIVECCD
    assert np.all(model.geom_margin == 0.0)
    seats = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"seat_{i}") for i in range(1, 6)]
    others = np.setdiff1d(np.arange(model.ngeom), seats)
    assert np.allclose(model.geom_solref[others], [0.005, 1.0])
    assert np.allclose(model.geom_solref[seats], [SEAT_SOLREF_S, 1.0])
    assert np.allclose(model.geom_solimp[:, :3], [0.95, 0.99, 0.0005])


def test_switch_collides_only_with_box_and_hooks() -> None:
    model = build_estop_model(EstopSceneParams())
    switch = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, g) for g in SWITCH_GEOMS]
    box = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "box")
    for s in switch:
        for g in range(model.ngeom):
            pair = (model.geom_contype[s] & model.geom_conaffinity[g]) or (
                model.geom_contype[g] & model.geom_conaffinity[s]
            )
            root_parent = model.geom_bodyid[g]
            while root_parent not in (0, box):
                root_parent = model.body_parentid[root_parent]
            if pair:
                assert root_parent == box, mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g)


def test_per_episode_deviations_move_the_true_box_and_switch() -> None:
    params = EstopSceneParams(box_dx_m=0.002, box_dy_m=-0.001, box_yaw_rad=0.03, z_u_m=0.0015)
    sim = MujocoSim.from_model(build_estop_model(params))
    mujoco.mj_forward(sim.model, sim.data)
    snap = SimTruth(sim).snapshot()
    box_nominal, _ = nominal_frames(3)["box"]
    assert np.allclose(np.subtract(snap.box_position_m, box_nominal), [0.002, -0.001, 0.0])
    assert snap.box_yaw_rad == pytest.approx(0.03)
    assert snap.z_u_true_m == pytest.approx(0.0015)


@pytest.mark.parametrize(("params", "message"), [
    (EstopSceneParams(slot=6), "unknown slot 6; slots are 1, 2, 3, 4, 5"),
    (EstopSceneParams(friction=0.0), "friction must be positive, got 0.0"),
    (EstopSceneParams(hook_stiffness_nm_rad=-1.0), "the latch stiffness must be positive"),
])
def test_an_impossible_episode_is_refused(params: EstopSceneParams, message: str) -> None:
    with pytest.raises(SimError, match=message):
        build_estop_model(params)


def test_the_latch_stiffness_and_the_grasp_offset_are_the_episodes() -> None:
    params = EstopSceneParams(hook_stiffness_nm_rad=2.5, z_u_m=-0.002)
    model = build_estop_model(params)
    hooks = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, hook_joint_name(i))
             for i in range(1, 6)]
    assert np.all(model.jnt_stiffness[hooks] == 2.5)
    switch = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "switch")
    assert model.body_pos[switch][2] == pytest.approx(TOOL_LENGTH_NOMINAL_M - 0.002)
    assert np.all(build_estop_model(EstopSceneParams()).jnt_stiffness[hooks] == 1.0)
