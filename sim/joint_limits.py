"""The joint limits of the simulated robot: the bounds its servo references are kept in, and
the count that lets ``MujocoRobot.step`` skip the clamp far from them.

The references stay inside the joint ranges (and a position servo's ``ctrlrange``, which
MuJoCo clamps ``ctrl`` to): a reference past a limit would wind up, and the arm would sit at
the limit until the commands had undone the excess. Far from every bound the clamp is an
identity (~0.6 us a step saved by skipping it): the references' room to their bounds
(:func:`reference_room`) is counted down by the most a step can move a reference
(:func:`reference_step_max`) and looked at again when spent.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mujoco
import numpy as np
from numpy.typing import NDArray

from sim.arm_drive import JointActuation

FloatArray = NDArray[np.float64]


def reference_bounds(model: mujoco.MjModel, joints: Sequence[int],
                     actuations: Sequence[JointActuation]) -> tuple[FloatArray, FloatArray]:
    """The lower and upper bound [rad] of each joint's reference: its range where it is
    limited, narrowed to its position servo's ``ctrlrange``; -inf / inf where none."""
    n = len(joints)
    q_lo = np.full(n, -math.inf)
    q_hi = np.full(n, math.inf)
    for i, (j, a) in enumerate(zip(joints, actuations, strict=True)):
        if model.jnt_limited[j]:
            q_lo[i], q_hi[i] = model.jnt_range[j]
        if a.kind == "servo" and model.actuator_ctrllimited[a.actuator]:
            lo, hi = model.actuator_ctrlrange[a.actuator]
            q_lo[i], q_hi[i] = max(q_lo[i], lo), min(q_hi[i], hi)
    return q_lo, q_hi


def reference_step_max(speed_rad_s: float, dt: float, *commands: FloatArray) -> float:
    """The most a reference moves in one physics step of ``dt`` [s] [rad] when no command is
    faster than ``speed_rad_s`` (a command is clamped to the speed limit; the impedance's
    scaling keeps it too) nor than any of ``commands`` [rad/s] (a snapshot's, which another
    task's faster limit may have let through). The slack is far above the rounding of
    ``q_ref += dq``, so a reference with more room than this stays inside its bounds."""
    if commands:
        fastest = float(np.max(np.abs(commands[0]), initial=0.0))
        for c in commands[1:]:
            fastest = max(fastest, float(np.max(np.abs(c), initial=0.0)))
        speed_rad_s = max(speed_rad_s, fastest)
    return speed_rad_s * dt * (1.0 + 1e-6) + 1e-12


def reference_room(q_ref: FloatArray, lo: list[float], hi: list[float]) -> float:
    """The smallest distance [rad] of a reference in ``q_ref`` from its bound in ``lo`` /
    ``hi`` (Python floats), just after the clamp (0 at a bound, inf with none). A NaN
    reference counts no distance: the clamp leaves it NaN as well, so skipping it is the
    same."""
    room = math.inf
    for q, q_lo, q_hi in zip(q_ref.tolist(), lo, hi, strict=True):
        room = min(room, q - q_lo, q_hi - q)
    return room
