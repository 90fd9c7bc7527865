"""KinematicReadings: the joint and flange readings are MuJoCo's, through views or copies."""

from __future__ import annotations

import mujoco
import numpy as np

from sim import ESTOP_HOME_Q, MujocoSim
from sim.kinematic_readings import KinematicReadings
from tests.sim.arm_in_scene import bare_arm


def _arm() -> tuple[MujocoSim, np.ndarray, np.ndarray, int]:
    """The built-in arm off home and moving: qpos and dof addresses, the flange."""
    sim, qadr, vadr, flange = bare_arm(np.add(ESTOP_HOME_Q, [0.1, -0.05, 0.08, 0.02, -0.03, 0.2]))
    sim.data.qvel[vadr] = [0.3, -0.2, 0.1, 0.05, -0.4, 0.6]
    return sim, qadr, vadr, flange


def test_the_readings_are_mujocos_after_a_refresh() -> None:
    sim, qadr, vadr, flange = _arm()
    m, d = sim.model, sim.data
    readings = KinematicReadings(m, d, qadr, vadr, flange)
    readings.refresh()
    jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jacp, jacr, flange)
    assert np.array_equal(readings.q, d.qpos[qadr])
    assert np.array_equal(readings.qd, d.qvel[vadr])
    assert np.array_equal(readings.pos, d.site_xpos[flange])
    assert np.array_equal(readings.rot, d.site_xmat[flange].reshape(3, 3))
    assert np.array_equal(readings.jac, np.vstack([jacp, jacr])[:, vadr])


def test_joints_out_of_order_are_gathered_to_the_same_numbers() -> None:
    """Reversed joints are no run of addresses: copies (take) instead of views, same values."""
    sim, qadr, vadr, flange = _arm()
    m, d = sim.model, sim.data
    in_order = KinematicReadings(m, d, qadr, vadr, flange)
    reversed_ = KinematicReadings(m, d, qadr[::-1].copy(), vadr[::-1].copy(), flange)
    in_order.refresh()
    reversed_.refresh()
    assert np.array_equal(reversed_.q, in_order.q[::-1])
    assert np.array_equal(reversed_.qd, in_order.qd[::-1])
    assert np.array_equal(reversed_.jac, in_order.jac[:, ::-1])


def test_the_arrays_stay_the_same_from_one_refresh_to_the_next() -> None:
    """The owner binds them once: a refresh overwrites them in place."""
    sim, qadr, vadr, flange = _arm()
    readings = KinematicReadings(sim.model, sim.data, qadr, vadr, flange)
    arrays = [readings.q, readings.qd, readings.pos, readings.rot, readings.jac]
    readings.refresh()
    before = [a.copy() for a in arrays]
    mujoco.mj_step(sim.model, sim.data)
    readings.refresh()
    assert all(a is b for a, b in zip(arrays, [readings.q, readings.qd, readings.pos,
                                               readings.rot, readings.jac], strict=True))
    assert not np.array_equal(before[0], readings.q)  # the arm moved: new values, same arrays
    assert not np.array_equal(before[4], readings.jac)
