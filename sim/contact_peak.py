"""The true contact force on the tool over a run (:class:`ContactPeak`), in any scene.

Two peaks, both over the whole run, both unfiltered and noise free, sampled after every
physics step by ``sim.truth.TruthRecordingRobot``: the net contact force the environment
applies to the tool, and the largest force of one contact point. They read MuJoCo's own
contacts (``cfrc_ext`` or ``mj_contactForce``), never the filtered sensor
(docs/true_contact.md). The tool is a body and every body below it
(:func:`tool_body_ids`).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from sim.errors import SimError
from sim.estop_scene import TOOL_BODY
from sim.simulation import MujocoSim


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
