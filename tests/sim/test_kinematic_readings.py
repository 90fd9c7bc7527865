"""KinematicReadings: the joint and flange readings are MuJoCo's, through views or copies."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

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


def test_written_into_given_arrays_the_readings_are_the_same_numbers() -> None:
    """write_into: the caller's arrays (a controller's input buffers) get the values now and
    at every refresh, bit for bit those of readings kept in arrays of their own."""
    sim, qadr, vadr, flange = _arm()
    m, d = sim.model, sim.data
    own = KinematicReadings(m, d, qadr, vadr, flange)
    given = KinematicReadings(m, d, qadr, vadr, flange)
    own.refresh()
    given.refresh()
    frame = np.zeros(3 + 9 + 36 + 1)[1:]  # views at an odd offset, as a frame's parts are
    pos, rot, jac = frame[:3], frame[3:12].reshape(3, 3), frame[12:].reshape(6, 6)
    given.write_into(pos, rot, jac)
    assert given.pos is pos and given.rot is rot and given.jac is jac
    assert np.array_equal(pos, own.pos) and np.array_equal(jac, own.jac)
    for _ in range(3):
        mujoco.mj_step(m, d)
        own.refresh()
        given.refresh()
        assert np.array_equal(pos, own.pos) and np.array_equal(rot, own.rot)
        assert np.array_equal(jac, own.jac)
    assert not np.shares_memory(pos, d.site_xpos)  # a copy: the live view would move on


def test_arrays_of_another_shape_are_refused() -> None:
    sim, qadr, vadr, flange = _arm()
    readings = KinematicReadings(sim.model, sim.data, qadr, vadr, flange)
    with pytest.raises(ValueError, match=r"jac needs shape \(6, 6\), not \(6, 5\)"):
        readings.write_into(np.zeros(3), np.zeros((3, 3)), np.zeros((6, 5)))
