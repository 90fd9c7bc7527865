"""MujocoSim: names and ids, and the physics state a snapshot holds."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest

from sim import EstopSceneParams, MujocoSim, SimError, build_estop_model

_PENDULUM = """<mujoco><worldbody><body><joint type="hinge" axis="1 0 0"/>
<geom type="capsule" fromto="0 0 0 0 0 -0.3" size="0.02"/></body></worldbody></mujoco>"""


def test_the_physics_state_restores_a_run_bit_for_bit() -> None:
    sim = MujocoSim.from_model(build_estop_model(EstopSceneParams(box_dx_m=0.001)))
    sim.data.qvel[:6] = [0.2, -0.1, 0.3, 0.1, -0.2, 0.4]
    for _ in range(20):
        mujoco.mj_step(sim.model, sim.data)
    saved = json.loads(json.dumps(sim.physics_state()))  # as a snapshot file holds it

    def run() -> np.ndarray:
        for _ in range(50):
            mujoco.mj_step(sim.model, sim.data)
        return np.concatenate([sim.data.qpos, sim.data.qvel, [sim.data.time]])

    first = run()
    sim.restore_physics_state(saved)
    assert np.array_equal(run(), first)


def test_a_state_of_another_model_is_refused() -> None:
    other = MujocoSim.from_model(mujoco.MjModel.from_xml_string(_PENDULUM))
    sim = MujocoSim.from_model(build_estop_model(EstopSceneParams()))
    with pytest.raises(SimError, match=r"snapshot has \d+ physics values; this model needs"):
        sim.restore_physics_state(other.physics_state())


def test_an_unknown_name_lists_the_valid_ones() -> None:
    sim = MujocoSim.from_model(mujoco.MjModel.from_xml_string(_PENDULUM.replace(
        "<joint ", '<joint name="swing" ')))
    with pytest.raises(SimError, match="unknown joint 'swng'; joints are swing"):
        sim.id_of(mujoco.mjtObj.mjOBJ_JOINT, "swng")
