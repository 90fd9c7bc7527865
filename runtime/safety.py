"""The safety limits a run is held to, checked every tick: which one stops the robot, and why.

Step 3 of the control tick (docs/architecture.md, "The control tick"). The tick computes
the magnitudes it needs (solver.controller's ``monitor``: the rotation's distance to its
singularity, the filtered force and torque, ``qdot . qdot``); :meth:`SafetyMonitor.check`
adds the unfiltered wrench of this tick (an impact is over before the moving average shows
it: control reads the filtered signal, a hard stop must not wait for it), keeps the peaks,
and every :data:`~runtime.chatter.WINDOW_TICKS` ticks looks for a joint that chatters
(runtime.chatter). It returns the first limit passed, in this order: divergence (a value
not finite), ``max_force``, ``max_torque``, ``max_raw_force``, ``max_raw_torque``,
``euler_singularity``, ``chatter``. Stopping the robot and ending the run is the
executor's.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from runtime.chatter import (
    MIN_RMS_SPEED_RAD_S,
    WINDOW_TICKS,
    Chatter,
    chatter_text,
    find_chatter,
)
from runtime.trace import Trace

SINGULARITY_DEG = 85.0
"""The largest |theta| [deg] of a ZYX rotation before the run stops (the angles are
singular at 90 deg)."""
SINGULARITY_COS = math.cos(math.radians(SINGULARITY_DEG))
"""The same as the closest |cos(theta)| the tick's monitor may report."""

Breach = tuple[str, float, float, str, str]
"""A limit passed: its name, the measured value, the limit, their unit, and the detail
(what was seen, where the name does not say it all) -- ``runtime.trace.SafetyStop``'s
fields but the state and the time, which are the executor's."""


class SafetyMonitor:
    """The limits [N, N m] of the filtered and of the unfiltered wrench, read each tick from
    ``wrench_raw`` (the robot's, world axes); the trace whose joint columns ``cols_q`` the
    chatter test reads; the joints' names and the control period [s] for its message."""

    def __init__(self, *, max_force_n: float, max_torque_nm: float, max_raw_force_n: float,
                 max_raw_torque_nm: float, wrench_raw: Callable[[], np.ndarray],
                 trace: Trace, cols_q: slice, joints: Sequence[str], period_s: float) -> None:
        self._max_force = max_force_n
        self._max_torque = max_torque_nm
        self._max_raw_force = max_raw_force_n
        self._max_raw_torque = max_raw_torque_nm
        self._wrench_raw = wrench_raw  # bound once: no attribute chain per tick
        self._trace = trace
        self._cols_q = cols_q
        self._joints = tuple(joints)
        self._period_s = period_s
        self._chatter_in = WINDOW_TICKS  # ticks to the next look for chatter
        self.peak_force = 0.0
        """The largest filtered force [N] so far (and so on for the other three)."""
        self.peak_torque = 0.0
        self.peak_raw_force = 0.0
        self.peak_raw_torque = 0.0

    def check(self, min_cos: float, force: float, torque: float, qdot_sq: float
              ) -> Breach | None:
        """This tick's test of every limit, from the tick's ``monitor`` outputs; None: all
        are kept."""
        if force > self.peak_force:
            self.peak_force = force
        if torque > self.peak_torque:
            self.peak_torque = torque
        # The unfiltered wrench of this tick: an impact is over before the moving average
        # shows it (the filtered signal is for control; a hard stop watches the raw peak).
        fx, fy, fz, mx, my, mz = self._wrench_raw().tolist()
        raw_force = math.hypot(fx, fy, fz)
        raw_torque = math.hypot(mx, my, mz)
        if raw_force > self.peak_raw_force:
            self.peak_raw_force = raw_force
        if raw_torque > self.peak_raw_torque:
            self.peak_raw_torque = raw_torque
        if not (math.isfinite(force) and math.isfinite(torque) and math.isfinite(qdot_sq)):
            return ("diverged", float("nan"), 0.0, "", "")
        if force > self._max_force:
            return ("max_force", force, self._max_force, "N", "")
        if torque > self._max_torque:
            return ("max_torque", torque, self._max_torque, "N m", "")
        if raw_force > self._max_raw_force:
            return ("max_raw_force", raw_force, self._max_raw_force, "N", "")
        if raw_torque > self._max_raw_torque:
            return ("max_raw_torque", raw_torque, self._max_raw_torque, "N m", "")
        if min_cos < SINGULARITY_COS:
            theta = math.degrees(math.acos(min(min_cos, 1.0)))
            return ("euler_singularity", theta, SINGULARITY_DEG, "deg", "")
        self._chatter_in -= 1  # the countdown here: a method call a tick saved
        if not self._chatter_in and (seen := self._chatter()) is not None:
            joints = self._joints
            name = joints[seen.joint] if seen.joint < len(joints) else f"joint {seen.joint}"
            return ("chatter", seen.rms_speed_rad_s, MIN_RMS_SPEED_RAD_S, "rad/s",
                    chatter_text(seen, name, self._period_s))
        return None

    def _chatter(self) -> Chatter | None:
        """A joint ringing at about the physics rate in the trace's last rows
        (runtime.chatter): every WINDOW_TICKS ticks (``check`` counts down in between)."""
        self._chatter_in = WINDOW_TICKS
        rows = self._trace.recent(WINDOW_TICKS)
        if rows is None:
            return None
        return find_chatter(rows[:, self._cols_q], self._period_s)
