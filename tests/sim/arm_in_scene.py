"""The one set-up the sim tests share: the built-in arm in the e-stop scene, settled at home."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import mujoco
import numpy as np

from sim import (
    ESTOP_HOME_Q_BY_SLOT,
    UR5E_FLANGE_SITE,
    UR5E_FT_SITE,
    UR5E_JOINT_NAMES,
    EstopSceneParams,
    FtSensorParams,
    MujocoRobot,
    MujocoSim,
    SimTruth,
    build_estop_model,
)


def arm_in_scene(scene: EstopSceneParams | mujoco.MjModel | None = None,
                 home_slot: int | None = None, sensor: FtSensorParams | None = None,
                 period_s: float = 0.001, latency_s: float = 0.0
                 ) -> tuple[MujocoRobot, SimTruth]:
    """The robot (reset: settled at home, F/T tared) and the truth probe of one scene.

    ``scene``: the scene's parameters (default: nominal), or a model already built (the
    scene around an arm from a file, with the built-in arm's names). ``home_slot``: the slot
    whose home pose the arm starts in (default: the scene's slot; 3 for a built model).
    ``sensor``: the F/T sensor (default: 10 ms filter, no noise). ``period_s`` [s]: the
    control period. ``latency_s`` [s]: the command latency.
    """
    params = scene if isinstance(scene, EstopSceneParams) else EstopSceneParams()
    model = scene if isinstance(scene, mujoco.MjModel) else build_estop_model(params)
    sim = MujocoSim.from_model(model)
    robot = MujocoRobot(sim, UR5E_JOINT_NAMES, UR5E_FLANGE_SITE, UR5E_FT_SITE, period_s,
                        sensor or FtSensorParams(), latency_s=latency_s)
    robot.reset(ESTOP_HOME_Q_BY_SLOT[params.slot if home_slot is None else home_slot])
    return robot, SimTruth(sim)


def bare_arm(q_rad: Sequence[float]) -> tuple[MujocoSim, np.ndarray, np.ndarray, int]:
    """The built-in arm in the nominal scene with no robot around it, its joints at ``q_rad``
    [rad], forward computed: the simulation, the joints' qpos and dof addresses, the flange
    site's id (for testing the robot's parts on their own)."""
    sim = MujocoSim.from_model(build_estop_model(EstopSceneParams()))
    m, d = sim.model, sim.data
    joints = [sim.id_of(mujoco.mjtObj.mjOBJ_JOINT, j) for j in UR5E_JOINT_NAMES]
    qadr = np.array([m.jnt_qposadr[j] for j in joints], dtype=np.intp)
    vadr = np.array([m.jnt_dofadr[j] for j in joints], dtype=np.intp)
    d.qpos[qadr] = q_rad
    mujoco.mj_forward(m, d)
    return sim, qadr, vadr, sim.id_of(mujoco.mjtObj.mjOBJ_SITE, UR5E_FLANGE_SITE)


def replays_exactly(robot: MujocoRobot, drive: Callable[[int], None], ticks: int) -> bool:
    """Save the robot's state (through JSON, as a snapshot file holds it), run ``ticks``
    ticks calling ``drive(tick)`` before each step, restore, run them again: True if
    joints, raw and filtered wrench and flange position are the same bit for bit."""
    import json

    snapshot = json.loads(json.dumps(robot.save_state()))

    def run() -> np.ndarray:
        out = []
        for i in range(ticks):
            drive(i)
            robot.step()
            out.append(np.concatenate([robot.joint_positions(), robot.wrench_raw(),
                                       robot.wrench(), robot.flange_position()]))
        return np.array(out)

    first = run()
    robot.restore_state(snapshot)
    return bool(np.array_equal(run(), first))
