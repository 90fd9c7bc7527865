"""An independent net contact force on the tool, for the tests of ``ContactPeak``."""

from __future__ import annotations

import mujoco
import numpy as np

from sim.simulation import MujocoSim


def net_contact_force_n(sim: MujocoSim, tool_bodies: set[int]) -> np.ndarray:
    """The sum, in world axes [N], of the forces of every contact on the tool now:
    ``mj_contactForce`` gives each in its contact frame (rows of ``contact.frame``: the
    normal, from geom1 to geom2, then the tangents) as geom1's force on geom2, so the tool
    takes it with + as geom2 and - as geom1 (a contact inside the tool: both, nothing)."""
    m, d = sim.model, sim.data
    total = np.zeros(3)
    f = np.zeros(6)
    for c in range(d.ncon):
        con = d.contact[c]
        sign = (int(m.geom_bodyid[con.geom2]) in tool_bodies) - (
            int(m.geom_bodyid[con.geom1]) in tool_bodies)
        if sign == 0 or con.efc_address < 0:
            continue
        mujoco.mj_contactForce(m, d, c, f)
        total += sign * (con.frame.reshape(3, 3).T @ f[:3])
    return total
