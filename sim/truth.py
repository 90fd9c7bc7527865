"""Ground truth of the e-stop scene, kept apart from the robot (the runtime never gets it).

:class:`SimTruth` reads the state at one instant; :class:`sim.contact_peak.ContactPeak`
follows a whole run (the largest true net contact force on the tool, and the largest of one
contact point), sampled by :class:`TruthRecordingRobot` after every physics step, and
:class:`SnapClock` (when the latch snapped) after every control period. They read MuJoCo's
own contacts and joints, never the filtered sensor (docs/true_contact.md).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from sim.contact_peak import ContactPeak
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
