"""When the physics has diverged: a non-finite state, or MuJoCo's own instability warning.

:class:`DivergenceCheck` looks once per control period (``MujocoRobot`` raises
``SimDivergedError`` when it answers True). It costs under a microsecond: MuJoCo's
bad-qpos, bad-qvel and bad-qacc warning counters are three consecutive entries of
``MjData.warning``, read through one live view, and the state's finiteness is one sum of
squares each of ``qpos`` and ``qacc``.
"""

from __future__ import annotations

import math

import mujoco

_BAD_QPOS, _BAD_QVEL, _BAD_QACC = (
    int(mujoco.mjtWarning.mjWARN_BADQPOS),
    int(mujoco.mjtWarning.mjWARN_BADQVEL),
    int(mujoco.mjtWarning.mjWARN_BADQACC),
)


class DivergenceCheck:
    """The check of ``data`` (its arrays are views made once: MjData's arrays never move)."""

    def __init__(self, data: mujoco.MjData) -> None:
        # mjWARN_BADQPOS, BADQVEL, BADQACC are three consecutive counters: one live view.
        assert _BAD_QVEL == _BAD_QPOS + 1 and _BAD_QACC == _BAD_QPOS + 2
        self._bad_warnings = data.warning.number[_BAD_QPOS:_BAD_QACC + 1]
        self._qpos, self._qacc = data.qpos, data.qacc

    def diverged(self) -> bool:
        """True if any dof's ``qpos`` or ``qacc`` is not finite, or MuJoCo reported a bad
        qpos, qvel or qacc."""
        bad = any(self._bad_warnings.tolist())  # one of the counters above zero
        # A sum of squares is finite iff every entry is (an entry near 1e154 would overflow
        # it, far beyond the 1e10 at which MuJoCo itself calls a value bad), and unlike a
        # plain dot product it never makes 0 * inf, so it raises no numpy warning.
        qpos, qacc = self._qpos, self._qacc
        return bad or not math.isfinite(float(qacc.dot(qacc) + qpos.dot(qpos)))
