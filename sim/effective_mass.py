"""The effective mass of an arm at its flange along a direction: ``(u^T J M^-1 J^T u)^-1``.

What a contact along ``u`` feels of the whole arm at once (ISO/TS 15066's transient-contact
model takes it with the contact's stiffness ``k``: an impact at speed ``v`` peaks at
``F = v sqrt(m k)``; the runtime's impact-speed cap, ``runtime.impact``, asks for it through
``MujocoRobot.effective_mass_kg``). ``J`` is the flange site's translational Jacobian,
``M`` the joint-space inertia (armature included), both from MuJoCo at the data's pose.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def effective_mass_kg(model: mujoco.MjModel, data: mujoco.MjData, site: int,
                      direction: FloatArray) -> float:
    """The arm's effective mass [kg] at ``site`` along the unit ``direction`` (world), at
    the pose in ``data`` (kinematics and ``qM`` computed, as after ``mj_forward``)."""
    jacp = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jacp, None, site)
    u = np.asarray(direction, dtype=float)
    row = (u @ jacp).reshape(1, model.nv)
    minv_row = row.copy()
    mujoco.mj_solveM(model, data, minv_row, row)
    inv = float((row @ minv_row.T).item())
    return math.inf if inv <= 0.0 else 1.0 / inv
