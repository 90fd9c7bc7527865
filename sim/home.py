"""Starting an episode at home: the drive's gains there, how long the arm settles, and the
check that the tool touches nothing before the wrist sensor is tared.

``MujocoRobot.reset`` puts the arm at its home pose, takes the drive's gains from the arm
there (:func:`drive_at_home`: the impedance's bandwidth from the flange's effective mass,
each joint's gain against the physics step), holds home for :data:`SETTLE_TIME_S` while
servos and hooks settle, and refuses a home where the tool is in contact
(:func:`tool_in_contact`): the tare would take the contact force for the tool's weight.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from sim.arm_drive import (
    DriveKind,
    GainReport,
    bandwidth_hz,
    gain_reports,
    impedance_gains,
    joint_inertias,
)
from sim.effective_mass import effective_mass_kg

SETTLE_TIME_S = 0.3
"""Time the arm holds home at ``reset`` before the tare [s]: servos and hooks settle."""


@dataclass(frozen=True)
class DriveAtHome:
    """The drive's figures at home: ``flange_mass_kg`` [kg], the arm's effective mass at the
    flange along the tool axis (tool included); for the impedance its ``bandwidth_hz`` [Hz]
    and gains ``w2`` [1/s^2], ``kd`` [1/s] (all three 0 for servos); ``gains``: each joint's
    effective gain against the physics step."""

    flange_mass_kg: float
    bandwidth_hz: float
    w2: float
    kd: float
    gains: list[GainReport]


def drive_at_home(model: mujoco.MjModel, data: mujoco.MjData, flange: int,
                  joint_names: list[str], kind: DriveKind, servo_kp: list[float],
                  dofs: NDArray[np.intp], dt: float) -> DriveAtHome:
    """The drive's figures for the arm as ``data`` holds it (at home, forward computed):
    ``flange`` the flange site (id), ``dofs`` the driven joints' dofs, ``dt`` [s] the physics
    step."""
    mass = effective_mass_kg(model, data, flange, data.site_xmat[flange].reshape(3, 3)[:, 2])
    bandwidth, w2, kd = 0.0, 0.0, 0.0
    if kind == "impedance":
        bandwidth = bandwidth_hz(mass)
        w2, kd = impedance_gains(bandwidth)
    gains = gain_reports(joint_names, kind, servo_kp, joint_inertias(model, data, dofs), dt, w2)
    return DriveAtHome(mass, bandwidth, w2, kd, gains)


def _in_subtree(model: mujoco.MjModel, body: int, root: int) -> bool:
    while body > 0:
        if body == root:
            return True
        body = int(model.body_parentid[body])
    return False


def tool_in_contact(model: mujoco.MjModel, data: mujoco.MjData, tool_body: int) -> bool:
    """True when a contact now touches ``tool_body`` (id) or a body below it."""
    for c in range(data.ncon):
        bodies = (
            int(model.geom_bodyid[data.contact.geom1[c]]),
            int(model.geom_bodyid[data.contact.geom2[c]]),
        )
        if any(_in_subtree(model, b, tool_body) for b in bodies):
            return True
    return False
