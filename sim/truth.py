"""Ground truth of the e-stop scene, kept apart from the robot (the runtime never gets it).

:class:`SimTruth` reads the state at one instant; :class:`ContactPeak` follows a whole run
(the largest true net contact force on the tool, and the largest of one contact point),
sampled by :class:`TruthRecordingRobot` after every physics step, and :class:`SnapClock`
(when the latch snapped) after every control period. They read MuJoCo's own contacts and
joints, never the filtered sensor (docs/true_contact.md).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from sim.errors import SimError
from sim.estop_scene import (
    BOX_BODY,
    HOOK_TIP_RADIUS_M,
    HOOK_TIP_Z_M,
    N_SLOTS,
    RIDGE_TOP_HEIGHT_M,
    SEAT_DEPTH_M,
    SLOT_OPENING_X_M,
    SLOT_OPENING_Y_M,
    SWITCH_BODY,
    SWITCH_GEOMS,
    TOOL_BODY,
    TOOL_LENGTH_NOMINAL_M,
    hook_joint_name,
    slot_offset_m,
)
from sim.ft_sensor import FtSensorParams
from sim.robot import MujocoRobot
from sim.simulation import MujocoSim

SEATED_TOLERANCE_M = 0.001
"""``seated``: switch bottom within this of the seat [m]."""

HOOK_REST_TOLERANCE_RAD = 0.01
"""``snapped``: hook within this of its rest stop [rad] (the ridge deflects it ~0.03-0.045 rad)."""

HOOK_DEFLECTED_RAD = 0.005
""":class:`SnapClock`: a hook past this [rad] is being pushed aside by the ridge; sensor-free,
so no noise can cross it (a hook at rest reads -0.0005). The ridge's pass deflects it
0.038-0.043 rad in most runs, 0.030 with the box 5 mm off in x and turned 3.4 deg (seed 1021
of the wide robustness ranges), and only 0.014-0.018 on robosuite's UR5e, whose softer drive
brings the switch down slightly turned so the ridge meets the hook's edge (its pull test then
holds: latched). A switch pushed in beside its hook never moves it. Arming earlier on the
same pass does not move the time of the return, so the usual labels do not change."""
HOOK_RETURN_SHARE = 0.3
""":class:`SnapClock`: the hook is back (the snap) once below ``HOOK_REST_TOLERANCE_RAD`` and
below this share of its deepest deflection: a pass of 0.04 rad returns at 0.01 as before, an
edge pass of 0.015 at 0.0045, not at once because it never went past the rest tolerance."""


@dataclass(frozen=True)
class TruthSnapshot:
    """What really holds at one instant.

    ``switch_in_slot``: the slot (1..5) whose opening the switch bottom has entered (inside
    the opening's footprint and below the top surface), else None. ``switch_bottom_in_slot_m``:
    switch bottom centre in that slot's frame [m] (in slot 3's frame when in none).
    ``seated``: in a slot with the bottom within ``SEATED_TOLERANCE_M`` of the seat.
    ``snapped``: in a slot, the ridge's flat face below the hook tip and the hook back at
    rest: the pose of a latch, which a switch pushed in beside its hook has too, so the
    episode's truth also asks :class:`SnapClock` for the hook's pass. ``hook_angle_rad``:
    that slot's hook deflection [rad] (0 at rest).
    ``max_contact_force_n``: largest normal force of any contact on the switch now [N].
    """

    seated: bool
    snapped: bool
    switch_in_slot: int | None
    switch_bottom_in_slot_m: tuple[float, float, float]
    hook_angle_rad: float
    z_u_true_m: float
    box_position_m: tuple[float, float, float]
    box_yaw_rad: float
    max_contact_force_n: float


class SimTruth:
    """Reads the true state of an e-stop episode from the simulation."""

    def __init__(self, sim: MujocoSim) -> None:
        self._sim = sim
        self._box = sim.id_of(mujoco.mjtObj.mjOBJ_BODY, BOX_BODY)
        self._switch = sim.id_of(mujoco.mjtObj.mjOBJ_BODY, SWITCH_BODY)
        self._switch_geoms = {sim.id_of(mujoco.mjtObj.mjOBJ_GEOM, g) for g in SWITCH_GEOMS}
        self._hook_qadr = [
            int(sim.model.jnt_qposadr[sim.id_of(mujoco.mjtObj.mjOBJ_JOINT, hook_joint_name(i))])
            for i in range(1, N_SLOTS + 1)
        ]
        self._force6 = np.zeros(6)

    def snapshot(self) -> TruthSnapshot:
        """The truth now (reads ``MjData`` as left by the last step)."""
        m, d = self._sim.model, self._sim.data
        box_p = d.xpos[self._box].copy()
        box_r = d.xmat[self._box].reshape(3, 3)
        bottom = d.xpos[self._switch]  # switch body origin = its bottom centre
        local = box_r.T @ (bottom - box_p)
        in_slot: int | None = None
        rel = local.copy()
        rel[0] -= slot_offset_m(3)
        for i in range(1, N_SLOTS + 1):
            candidate = local - [slot_offset_m(i), 0.0, 0.0]
            if (
                abs(candidate[0]) < SLOT_OPENING_X_M / 2
                and abs(candidate[1]) < SLOT_OPENING_Y_M / 2
                and candidate[2] < 0.0
            ):
                in_slot, rel = i, candidate
        seated = in_slot is not None and abs(rel[2] + SEAT_DEPTH_M) < SEATED_TOLERANCE_M
        hook = 0.0
        snapped = False
        if in_slot is not None:
            hook = float(d.qpos[self._hook_qadr[in_slot - 1]])
            ridge_top = rel[2] + RIDGE_TOP_HEIGHT_M
            below_tip = ridge_top < HOOK_TIP_Z_M - HOOK_TIP_RADIUS_M / 2
            snapped = below_tip and hook < HOOK_REST_TOLERANCE_RAD
        max_force = 0.0
        for c in range(d.ncon):
            con = d.contact[c]
            if con.geom1 in self._switch_geoms or con.geom2 in self._switch_geoms:
                mujoco.mj_contactForce(m, d, c, self._force6)
                max_force = max(max_force, float(self._force6[0]))
        switch_z = float(m.body_pos[self._switch][2])
        yaw = math.atan2(box_r[1, 0], box_r[0, 0])
        return TruthSnapshot(
            seated=bool(seated),
            snapped=bool(snapped),
            switch_in_slot=in_slot,
            switch_bottom_in_slot_m=(float(rel[0]), float(rel[1]), float(rel[2])),
            hook_angle_rad=hook,
            z_u_true_m=switch_z - TOOL_LENGTH_NOMINAL_M,
            box_position_m=(float(box_p[0]), float(box_p[1]), float(box_p[2])),
            box_yaw_rad=yaw,
            max_contact_force_n=max_force,
        )

    def true_slot_frame(self, slot: int) -> tuple[np.ndarray, np.ndarray]:
        """True world pose (position [m], rotation) of ``slot``'s frame: for tests and sweeps."""
        d = self._sim.data
        box_r = d.xmat[self._box].reshape(3, 3).copy()
        p = d.xpos[self._box] + box_r @ np.array([slot_offset_m(slot), 0.0, 0.0])
        return p, box_r


def tool_body_ids(model: mujoco.MjModel, tool_body: str = TOOL_BODY) -> np.ndarray:
    """The ids of ``tool_body`` and every body below it (the adapter and the held part)."""
    root = int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, tool_body))
    in_tool = np.zeros(model.nbody, dtype=bool)
    for body in range(model.nbody):
        k = body
        while k > 0 and k != root:
            k = int(model.body_parentid[k])
        in_tool[body] = k == root and root >= 0
    return np.flatnonzero(in_tool)


def tool_geom_mask(model: mujoco.MjModel, tool_body: str = TOOL_BODY) -> np.ndarray:
    """Boolean per geom: True for the geoms of ``tool_body`` and every body below it (the
    adapter and the held switch)."""
    in_tool = np.zeros(model.nbody, dtype=bool)
    in_tool[tool_body_ids(model, tool_body)] = True
    return np.asarray(in_tool[model.geom_bodyid], dtype=bool)


def cfrc_ext_is_contacts_only(model: mujoco.MjModel) -> bool:
    """True when ``MjData.cfrc_ext`` holds contact forces alone: besides contacts,
    ``mj_rnePostConstraint`` adds ``xfrc_applied`` (the project never writes it) and the
    forces of connect and weld equalities and of flexes, so a model with any of those is
    summed from its contacts instead."""
    return model.neq == 0 and model.nflex == 0


_RNE_POST_SENSORS = frozenset(int(t) for t in (
    mujoco.mjtSensor.mjSENS_FORCE, mujoco.mjtSensor.mjSENS_TORQUE,
    mujoco.mjtSensor.mjSENS_ACCELEROMETER, mujoco.mjtSensor.mjSENS_FRAMELINACC,
    mujoco.mjtSensor.mjSENS_FRAMEANGACC))
"""Sensors for which ``mj_step`` runs ``mj_rnePostConstraint`` (which fills ``cfrc_ext``)."""


class ContactPeak:
    """The true contact force on the tool over a run: two peaks [N].

    ``peak_n``: the largest norm of the NET contact force the environment applies to the
    tool (every body of the tool subtree: adapter and held part), in world axes: the force
    part of what the wrist sensor measures, without the tool's inertia and weight. A flat
    face pressed with 40 N spreads it over several contact points; their sum is the 40 N.
    ``peak_point_n``: the largest norm of the force of any ONE contact point (normal and
    both tangential components; the torsional and rolling parts are moments). It is the
    larger one where contacts push the tool from opposite sides (a wedged part: they cancel
    in the net), the smaller one on a face (the load split over its points).

    The net is MuJoCo's ``cfrc_ext`` summed over the tool's bodies (``mj_rnePostConstraint``
    fills it at every step: the scenes have ``<force>``/``<torque>`` sensors); a contact
    between two tool bodies adds opposite forces to both, so it cancels. Where ``cfrc_ext``
    would also hold equality or flex forces (:func:`cfrc_ext_is_contacts_only`), the net is
    summed from the tool's contacts. This is the simulator's truth: no sensor filter, no
    tare, no noise, so it may exceed the filtered wrist force the runtime sees.
    """

    def __init__(self, sim: MujocoSim, tool_body: str = TOOL_BODY, *,
                 from_cfrc_ext: bool | None = None) -> None:
        """``from_cfrc_ext``: read the net from ``cfrc_ext`` (None: where it holds contacts
        alone and a sensor makes MuJoCo fill it); False sums the contacts (any model)."""
        self._sim = sim
        m = sim.model
        bodies = tool_body_ids(m, tool_body)
        # MuJoCo numbers bodies depth first, so a subtree is one run of ids: one live view
        # of the tool's rows of cfrc_ext (its force part, world axes) serves every sample.
        lo, hi = int(bodies[0]), int(bodies[-1]) + 1
        if hi - lo != bodies.size:
            raise SimError(f"the bodies below {tool_body!r} are not numbered in one run")
        filled = any(int(t) in _RNE_POST_SENSORS for t in m.sensor_type)
        if from_cfrc_ext is None:
            from_cfrc_ext = filled and cfrc_ext_is_contacts_only(m)
        if from_cfrc_ext and not filled:
            raise SimError("cfrc_ext is filled only by a force, torque or acceleration sensor")
        self._cfrc_ext = sim.data.cfrc_ext[lo:hi, 3:6] if from_cfrc_ext else None
        self.reads_cfrc_ext = bool(from_cfrc_ext)
        """True: the net is read from ``cfrc_ext``; False: summed from the contacts."""
        self._tool_bodies = frozenset(range(lo, hi))
        # A set of ints, not a numpy mask: per contact, a set lookup is the cheapest test
        # (this runs every physics step).
        self._geom_body = m.geom_bodyid.tolist()
        self._tool_geoms = frozenset(g for g, b in enumerate(self._geom_body) if lo <= b < hi)
        self._force6 = np.zeros(6)
        # The contact list once: its fields are read from MjData at each access (the
        # current contacts), without the ~0.5 us of making the list every sample.
        self._contacts = sim.data.contact
        # An elliptic cone's contact force in the contact frame IS its efc_force rows
        # (normal, then the tangential ones): mj_contactForce copies them. Read directly,
        # the same numbers at a third of the cost; a pyramidal cone needs the decoding.
        self._elliptic = int(m.opt.cone) == int(mujoco.mjtCone.mjCONE_ELLIPTIC)
        self.peak_n = 0.0
        """Largest norm of the net contact force on the tool so far [N]."""
        self.peak_point_n = 0.0
        """Largest norm of one contact point's force on the tool so far [N]."""

    def sample(self) -> None:
        """Look at the contacts now (``MjData`` as left by the last step)."""
        d = self._sim.data
        if d.ncon == 0:  # most ticks before contact: keep them cheap
            return
        if self._cfrc_ext is not None:
            # Python floats over the tool's few rows: no array made per sample.
            fx = fy = fz = 0.0
            for x, y, z in self._cfrc_ext.tolist():
                fx += x
                fy += y
                fz += z
            net = fx * fx + fy * fy + fz * fz
        else:
            net = self._net_from_contacts_squared()
        if net > self.peak_n * self.peak_n:
            self.peak_n = math.sqrt(net)
        self._sample_points()

    def _net_from_contacts_squared(self) -> float:
        """The squared norm of the sum, in world axes, of the tool's contact forces [N^2]:
        ``mj_contactForce`` gives each in its contact frame (rows: normal, tangents), from
        geom1 onto geom2; the tool gets it with the sign of being geom2."""
        m, d = self._sim.model, self._sim.data
        f, body, tool = self._force6, self._geom_body, self._tool_bodies
        total = np.zeros(3)
        for c, (g1, g2) in enumerate(self._contacts.geom.tolist()):
            sign = float((body[g2] in tool) - (body[g1] in tool))
            if sign == 0.0 or self._contacts.efc_address[c] < 0:
                continue  # not the tool's, within the tool, or excluded (no force)
            mujoco.mj_contactForce(m, d, c, f)
            total += sign * (self._contacts.frame[c].reshape(3, 3).T @ f[:3])
        return float(total.dot(total))

    def _sample_points(self) -> None:
        d = self._sim.data
        tool = self._tool_geoms
        best = self.peak_point_n * self.peak_point_n
        if self._elliptic:
            # Every contact's force rows are among efc_force's, so no contact's squared
            # norm exceeds the sum of squares of them all: below the peak (less room for
            # the rounding of either sum), no contact can raise it. After the first
            # impact, nearly every sample ends here (seeds 0, 1: all but 2-3 of ~5000 in
            # contact), for a dot product instead of the walk over the contacts.
            efc = d.efc_force
            if float(efc.dot(efc)) < best * (1.0 - 1e-9):
                return
        contacts = self._contacts
        where: list[int] | None = None  # the contacts' efc rows, read at the first tool one
        for c, (g1, g2) in enumerate(contacts.geom.tolist()):
            if g1 in tool or g2 in tool:
                # Python floats: the same products and sums as on numpy scalars, at a
                # fraction of the cost (indexing and arithmetic on np.float64 ~0.1 us each).
                if self._elliptic:
                    if where is None:
                        where, dims = contacts.efc_address.tolist(), contacts.dim.tolist()
                    a = where[c]
                    if a < 0:  # excluded: no force (mj_contactForce's zeros)
                        continue
                    if dims[c] == 1:  # a frictionless contact: the normal force alone
                        f0 = efc[a]
                        squared = f0 * f0
                    else:
                        f0, f1, f2 = efc[a:a + 3].tolist()
                        squared = f0 * f0 + f1 * f1 + f2 * f2
                else:
                    f = self._force6
                    mujoco.mj_contactForce(self._sim.model, d, c, f)
                    f0, f1, f2 = f[:3].tolist()
                    squared = f0 * f0 + f1 * f1 + f2 * f2
                if squared > best:
                    best = squared
                    self.peak_point_n = math.sqrt(squared)


class SnapClock:
    """When the latch snapped: the simulator's ground-truth snap time [s].

    A snap is a hook of any slot first deflected past ``HOOK_DEFLECTED_RAD`` by the passing
    ridge and then back within ``HOOK_REST_TOLERANCE_RAD`` of its rest stop (and below
    ``HOOK_RETURN_SHARE`` of its deepest deflection, for a shallow edge pass): the moment the
    ridge's flat face slips under the hook tip, as :class:`SimTruth` decides ``snapped``.
    ``snap_time_s`` is the time of the first such return on the runtime's clock (the trace's
    ``time_s``): control periods sampled times the period, so the first tick whose sensor
    reading can show the snap. Not MuJoCo's ``data.time``, which also counts the settling
    steps of ``reset`` (about 0.3 s). After ``run --from SNAPSHOT`` it counts from the
    resumed tick, not from the snapshot's start, unless the snapshot carries the clock
    (:meth:`state`, saved with the robot's state): then it goes on as if never paused. None
    while it has not happened. Sampled after every control period; reads five joint angles,
    so it costs well under a microsecond.

    It is also the history that ``snapped`` needs: the end pose alone (the ridge below the
    hook tip, the hook at rest) is met too by a switch pushed in beside its hook, which never
    deflected it (a weak, repeated push on a box 3 mm off did that), and such a switch is
    not latched. The episode's truth is ``snapped`` only with a snap time.
    """

    def __init__(self, sim: MujocoSim, control_period_s: float) -> None:
        self._sim = sim
        self._period_s = control_period_s
        self._periods = 0
        self._qadr = np.array([
            int(sim.model.jnt_qposadr[sim.id_of(mujoco.mjtObj.mjOBJ_JOINT, hook_joint_name(i))])
            for i in range(1, N_SLOTS + 1)
        ])
        self._armed = [False] * N_SLOTS
        self._deepest = [0.0] * N_SLOTS  # each hook's largest deflection so far [rad]
        self._qpos = sim.data.qpos  # MjData's arrays never move
        # The hooks' angles as one live view when their qpos addresses are consecutive (a
        # view's tolist costs half a gather's).
        adr = self._qadr
        run = bool(np.all(np.diff(adr) == 1))
        self._hooks = sim.data.qpos[int(adr[0]):int(adr[-1]) + 1] if run else None
        self.snap_time_s: float | None = None

    def state(self) -> dict[str, Any]:
        """The clock's state, JSON data: saved with a snapshot, so a resumed run keeps it."""
        return {"periods": self._periods, "armed": list(self._armed),
                "deepest": list(self._deepest), "snap_time_s": self.snap_time_s}

    def restore(self, state: dict[str, Any]) -> None:
        """Go on from :meth:`state`."""
        self._periods = int(state["periods"])
        self._armed = [bool(a) for a in state["armed"]]
        self._deepest = [float(a) for a in state.get("deepest", [0.0] * N_SLOTS)]
        t = state["snap_time_s"]
        self.snap_time_s = None if t is None else float(t)

    def sample(self) -> None:
        """Look at the hooks now (``MjData`` as left by the last step)."""
        self._periods += 1
        if self.snap_time_s is not None:
            return
        # Plain floats, not numpy: five comparisons in Python cost ~1 us, the same in
        # numpy (a gather, two compares, an or, np.any) ~5 us, every control period.
        armed, deepest = self._armed, self._deepest
        hooks = self._qpos.take(self._qadr) if self._hooks is None else self._hooks
        for i, q in enumerate(hooks.tolist()):
            if q > deepest[i]:
                deepest[i] = q
            if not armed[i]:
                armed[i] = q > HOOK_DEFLECTED_RAD
            elif q < HOOK_REST_TOLERANCE_RAD and q < HOOK_RETURN_SHARE * deepest[i]:
                self.snap_time_s = self._periods * self._period_s
                return


class TruthRecordingRobot(MujocoRobot):
    """A :class:`MujocoRobot` that lets a :class:`ContactPeak` sample after every step.

    ``tool_body``: the scene's tool (its geoms and those of every body below it count).
    The runtime drives it through the ``Robot`` protocol like any robot; nothing of the
    truth is reachable through that protocol. The sample is taken after every physics step,
    so a control period of several steps misses no impact.
    """

    def __init__(self, sim: MujocoSim, joints: Sequence[str], flange_site: str, ft_site: str,
                 control_period_s: float, sensor: FtSensorParams, *,
                 tool_body: str = TOOL_BODY, **kwargs: Any) -> None:
        self.contact_peak = ContactPeak(sim, tool_body)
        super().__init__(sim, joints, flange_site, ft_site, control_period_s, sensor,
                         on_physics_step=self.contact_peak.sample, **kwargs)
        self._snap_clock: SnapClock | None = None

    @property
    def snap_clock(self) -> SnapClock | None:
        """Set by the wiring layer in the e-stop scene (the peg scene has no latch). It
        samples after every control period (it counts them: the trace's ``time_s``), as
        the robot's period hook: no ``step`` of this class wrapped around the robot's."""
        return self._snap_clock

    @snap_clock.setter
    def snap_clock(self, clock: SnapClock | None) -> None:
        self._snap_clock = clock
        self._on_period = None if clock is None else clock.sample

    def save_state(self) -> dict[str, Any]:
        """The robot's state, the true contact peaks so far and, in the e-stop scene, the
        snap clock's (its history): a resumed run's truth covers the whole run, as the
        runtime's own peaks do."""
        state = super().save_state()
        state["contact_peak_n"] = [self.contact_peak.peak_n, self.contact_peak.peak_point_n]
        if self.snap_clock is not None:
            state["snap_clock"] = self.snap_clock.state()
        return state

    def restore_state(self, state: dict[str, Any]) -> None:
        super().restore_state(state)
        if "contact_peak_n" in state:  # older snapshots: none, the peaks start at 0
            net, point = (float(v) for v in state["contact_peak_n"])
            self.contact_peak.peak_n, self.contact_peak.peak_point_n = net, point
        if self.snap_clock is not None and "snap_clock" in state:  # older snapshots: none
            self.snap_clock.restore(state["snap_clock"])
