"""ContactPeak on the e-stop scene: the net and the single-point true contact force on the
tool, sampled after every physics step by TruthRecordingRobot."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim import (
    ESTOP_HOME_Q_BY_SLOT,
    TOOL_LENGTH_NOMINAL_M,
    UR5E_FLANGE_SITE,
    UR5E_FT_SITE,
    UR5E_JOINT_NAMES,
    EstopSceneParams,
    FtSensorParams,
    MujocoSim,
    SimError,
    SimTruth,
    TruthRecordingRobot,
    build_estop_model,
)
from sim.contact_peak import ContactPeak, tool_body_ids, tool_geom_mask
from sim.estop_scene import SLOT_PITCH_M
from tests.sim.cartesian_press import press_at, press_into_slot
from tests.sim.net_contact import net_contact_force_n


def _reference_peak_n(sim: MujocoSim, tool_geoms: set[int]) -> float:
    """The largest contact force norm on the tool now, read independently of ContactPeak:
    straight from the constraint forces (with elliptic cones a contact's force in its own
    frame is efc_force[efc_address : efc_address + 3], normal first)."""
    d = sim.data
    best = 0.0
    for c in range(d.ncon):
        con = d.contact[c]
        if con.geom1 in tool_geoms or con.geom2 in tool_geoms:
            a = con.efc_address
            best = max(best, float(np.linalg.norm(d.efc_force[a:a + 3])))
    return best


def test_contact_peak_is_the_largest_true_contact_force_over_the_run() -> None:
    """TruthRecordingRobot samples the true contact force after every step: both peaks are
    0 while nothing touches; over a press the point peak equals the largest per-step
    single-contact reference, and bounds the largest normal force the snapshot saw on the
    switch (the net peak: tests/e2e/test_true_contact.py)."""
    sim = MujocoSim.from_model(build_estop_model(EstopSceneParams()))
    robot = TruthRecordingRobot(sim, UR5E_JOINT_NAMES, UR5E_FLANGE_SITE, UR5E_FT_SITE, 0.001,
                                FtSensorParams())
    robot.reset(ESTOP_HOME_Q_BY_SLOT[3])
    assert sim.model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC  # the reference's premise
    tool = {int(g) for g in np.flatnonzero(tool_geom_mask(sim.model))}
    names = {mujoco.mj_id2name(sim.model, mujoco.mjtObj.mjOBJ_GEOM, g) for g in tool}
    assert {"adapter", "switch_block", "switch_ridge"} <= names
    for _ in range(50):
        robot.step()
    assert robot.contact_peak.peak_n == 0.0 and robot.contact_peak.peak_point_n == 0.0
    reference: list[float] = []
    step = robot.step

    def step_and_check() -> None:
        step()
        reference.append(_reference_peak_n(sim, tool))

    robot.step = step_and_check  # type: ignore[method-assign]
    log = press_into_slot(robot, SimTruth(sim), 3, TOOL_LENGTH_NOMINAL_M)
    assert log.final is not None and log.final.snapped
    point = robot.contact_peak.peak_point_n
    assert point > 10.0  # a 20 N press
    assert abs(point - max(reference)) < 1e-9 * max(1.0, point)
    assert point >= log.max_contact_force_n - 1e-9


def test_a_flat_face_pressed_at_40_n_is_40_n_of_net_contact_force_on_the_tool() -> None:
    """The switch's flat bottom held on the box top at 40 N (between slots 3 and 4): the
    load is split over 4 contact points, each far below 40 N, while the net contact force
    on the tool (what ContactPeak's peak_n follows) is the raw wrist force (the tool's
    weight is compensated and it is at rest) to 0.1 N."""
    sim = MujocoSim.from_model(build_estop_model(EstopSceneParams()))
    robot = TruthRecordingRobot(sim, UR5E_JOINT_NAMES, UR5E_FLANGE_SITE, UR5E_FT_SITE, 0.001,
                                FtSensorParams())
    robot.reset(ESTOP_HOME_Q_BY_SLOT[3])
    truth = SimTruth(sim)
    p, r = truth.true_slot_frame(3)
    above = p + r @ np.array([SLOT_PITCH_M / 2, 0.0, 0.0]) + [0.0, 0.0,
                                                             TOOL_LENGTH_NOMINAL_M + 0.008]
    log = press_at(robot, truth, above, r @ np.diag([1.0, -1.0, -1.0]), 40.0, 3.0)
    assert log.final is not None and log.final.switch_in_slot is None  # on the top face
    assert abs(log.fz_n[-1] - 40.0) < 0.5
    net = net_contact_force_n(sim, {int(b) for b in tool_body_ids(sim.model)})
    assert np.linalg.norm(net - robot.wrench_raw()[:3]) < 0.1
    tool = {int(g) for g in np.flatnonzero(tool_geom_mask(sim.model))}
    assert sim.data.ncon >= 3 and _reference_peak_n(sim, tool) < 0.5 * np.linalg.norm(net)
    assert robot.contact_peak.peak_n >= np.linalg.norm(net) - 1e-9


_BOX_ON_FLOOR = """<mujoco>
<option timestep="0.001"/>
<worldbody>
<geom name="floor" type="plane" size="1 1 0.01"/>
<body name="tool" pos="0 0 0.06"><freejoint/><geom type="box" size="0.05 0.05 0.05" mass="1"/>
</body>
</worldbody>
{sensor}
</mujoco>"""


def test_a_box_at_rest_on_the_floor_feels_its_weight_either_way_the_net_is_read() -> None:
    """Without a force sensor MuJoCo does not fill cfrc_ext: the contacts are summed; with
    one, cfrc_ext is read. Both give the 1 kg box's weight once it rests."""
    plain = MujocoSim.from_model(mujoco.MjModel.from_xml_string(_BOX_ON_FLOOR.format(sensor="")))
    with pytest.raises(SimError, match="cfrc_ext is filled only by"):
        ContactPeak(plain, "tool", from_cfrc_ext=True)
    sensed = MujocoSim.from_model(mujoco.MjModel.from_xml_string(_BOX_ON_FLOOR.format(
        sensor='<sensor><accelerometer site="s"/></sensor>').replace(
        '<freejoint/>', '<freejoint/><site name="s"/>')))
    for sim, reads in ((plain, False), (sensed, True)):
        peak = ContactPeak(sim, "tool")
        assert peak.reads_cfrc_ext is reads
        for _ in range(1000):
            mujoco.mj_step(sim.model, sim.data)
        peak.peak_n = peak.peak_point_n = 0.0  # forget the landing: the weight at rest
        peak.sample()
        g = -float(sim.model.opt.gravity[2])
        assert peak.peak_n == pytest.approx(g, rel=1e-3)
        assert peak.peak_point_n < peak.peak_n  # four corners share the weight
