"""What the controller adds to the task's joint velocities: joint limits and a posture.

The tick's least squares knows the task (the feature coordinates), not the arm's joints.
:class:`JointShaping` shapes its output before it is commanded:

- **Posture** (an arm with more joints than the six task coordinates): the redundant
  joints are pulled towards the home pose in the flange Jacobian's null space, where the
  flange does not move: ``qdot += N N^T k (q_home - q)``, ``N`` the unit null vector (one
  extra joint: ``J N = 0``). Without it the least squares' minimum-norm solution lets the
  extra freedom drift (issue 10: 8-11 deg over one cycle). ``N`` is recomputed every
  :data:`NULL_REFRESH_TICKS` ticks: it turns slowly, and the task's own feedback takes up
  what a stale one leaks into the flange. The pull along it is computed with it and held in
  between (it changes as slowly: ``k`` times 20 ms of travel).
- **Limits**: each joint's velocity is clamped so that over one period it ends no closer
  than :data:`LIMIT_MARGIN_RAD` to its limits (a joint already inside the margin may only
  move away). A clamped joint's share of the task is then missing: the task's feedback
  makes it up with the other joints where it can. Most ticks no joint is near a limit (the
  UR5e's +-2 pi never are): a test on four numbers finds that the clamp would leave every
  joint as it is and skips it (:meth:`JointShaping.clamp_is_identity`), so the command is
  the same to the bit at a third of the cost. Where every range is symmetric about zero
  (the UR5e's) one dot product ``q . q`` usually settles it first: each ``|q_j|`` is at
  most ``|q|``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

POSTURE_GAIN_PER_S = 1.0
"""How fast the redundant joints return to the home posture [1/s]."""
LIMIT_MARGIN_RAD = np.radians(0.5)
"""The distance kept from every joint limit [rad]: small, because an arm's task may need
nearly all of a joint's range (the e-stop approach takes robosuite's iiwa elbow to 119.0
deg of its 120: with a 2 deg margin it stalled there)."""
NULL_REFRESH_TICKS = 20
"""Ticks between two computations of the null vector."""
SKIP_SLACK = 1e-6
"""Relative room the clamp skip keeps beyond one period's travel: far more than the
rounding of the clamp's own arithmetic (~1e-16), so a skipped clamp is an identity."""
BALL_SLACK = 1.0 - 1e-9
"""The share of the ball's squared radius the first skip test allows: room for the rounding
of ``q . q`` (~1e-15 relative), so a joint inside by that test is inside."""


class JointShaping:
    """Limits ``lo``, ``hi`` [rad] (inf: none), the home posture [rad], the period [s]."""

    def __init__(self, lo: FloatArray, hi: FloatArray, home: FloatArray, period_s: float
                 ) -> None:
        n = len(home)
        self._lo = np.asarray(lo, dtype=float) + LIMIT_MARGIN_RAD
        self._hi = np.asarray(hi, dtype=float) - LIMIT_MARGIN_RAD
        self._home = np.array(home, dtype=float)
        self._inv_period = 1.0 / period_s
        self._redundant = n == 7  # one extra joint: a null vector by one 6x6 solve
        self._null = np.zeros(n)
        self._posture = np.zeros(n)  # the posture's joint rates [rad/s], held between refreshes
        self._posture_max = 0.0  # their largest magnitude [rad/s]
        self._count = 0
        self._room = np.zeros(n)
        self._limited = bool(np.any(np.isfinite(self._lo)) or np.any(np.isfinite(self._hi)))
        self.needed = self._redundant or self._limited
        """Whether there is anything to shape: a posture, or a finite limit."""
        self._period = period_s
        self._hi_min = float(np.min(self._hi)) if n else math.inf  # the nearest upper limit
        self._lo_max = float(np.max(self._lo)) if n else -math.inf
        # Every range symmetric about 0 (the UR5e's +-2 pi): |q_j| <= |q|, so one dot product
        # shows every joint inside the narrowest range (the first, cheapest skip test).
        symmetric = bool(n and np.all(np.isfinite(self._hi)) and np.all(self._lo == -self._hi))
        self._ball = float(np.min(self._hi)) if symmetric else None
        # For the joint-by-joint test: each range's centre and 1 / half-width (0 for an
        # unlimited joint, which then sits at 0). None where the four numbers serve: one
        # range for every joint, or a joint with one bound only (the four numbers are
        # exact there too, only more often refused).
        finite = np.isfinite(self._lo) & np.isfinite(self._hi)
        unlimited = ~np.isfinite(self._lo) & ~np.isfinite(self._hi)
        self._centre: FloatArray | None = None
        self._u = np.zeros(n)
        same = bool(np.all(self._lo == self._lo[0]) and np.all(self._hi == self._hi[0])) \
            if n else True
        if not same and np.all(finite | unlimited) and np.any(finite):
            lo_f, hi_f = np.where(finite, self._lo, 0.0), np.where(finite, self._hi, 0.0)
            half = np.where(finite, (hi_f - lo_f) / 2.0, np.inf)  # no inf - inf computed
            self._centre = (hi_f + lo_f) / 2.0
            self._inv_half = np.where(finite, 1.0 / half, 0.0)
            self._inv_half_min = float(1.0 / np.min(half))

    def apply(self, qdot: FloatArray, q: FloatArray, jac: FloatArray,
              speed_bound: float | None = None) -> None:
        """Shape ``qdot`` [rad/s] in place at joint positions ``q``, flange Jacobian ``jac``.

        ``speed_bound``: a bound on every ``|qdot|`` [rad/s] as given (the tick's
        ``sqrt(qdot . qdot)``, which it computes anyway), so the clamp's skip test need not
        read ``qdot``; None: read it."""
        if self._redundant:
            if self._count == 0:  # the null vector and the pull along it, every few ticks
                self._refresh_null(jac)
                null = self._null
                pull = POSTURE_GAIN_PER_S * float(null.dot(self._home - q))
                np.multiply(null, pull, out=self._posture)
                self._posture_max = float(np.max(np.abs(self._posture)))
            self._count = (self._count + 1) % NULL_REFRESH_TICKS
            qdot += self._posture
            if speed_bound is not None:
                speed_bound += self._posture_max
        if self._limited and not self.clamp_is_identity(qdot, q, speed_bound):
            room = self._room
            np.subtract(self._hi, q, out=room)
            room *= self._inv_period
            np.minimum(qdot, np.maximum(room, 0.0), out=qdot)
            np.subtract(self._lo, q, out=room)
            room *= self._inv_period
            np.maximum(qdot, np.minimum(room, 0.0), out=qdot)

    def clamp_is_identity(self, qdot: FloatArray, q: FloatArray,
                          speed_bound: float | None = None) -> bool:
        """True when every joint, at its speed in ``qdot`` [rad/s] (or at ``speed_bound``,
        a bound on all of them) for one period, stays clear of every margin from ``q``
        [rad]: then each clamp bound is beyond ``qdot`` and the clamp would change nothing
        (False on a non-finite value: the clamp decides)."""
        if speed_bound is None:
            vl = qdot.tolist()
            speed_bound = max(max(vl), -min(vl))
        travel = speed_bound * self._period * (1.0 + SKIP_SLACK) + 1e-12
        if self._ball is not None:
            # Each |q_j| <= |q| < the narrowest range less travel: inside by more than
            # ``travel``, the four numbers' answer at a third of their cost. Otherwise (a
            # NaN or inf too, which fails a comparison here) they decide.
            room = self._ball - travel
            if room > 0.0 and float(q.dot(q)) < room * room * BALL_SLACK:
                return True
        ql = q.tolist()
        if not math.isfinite(sum(ql) + speed_bound):
            return False
        if self._centre is None:  # one range for every joint, or a one-sided one
            return self._hi_min - max(ql) > travel and min(ql) - self._lo_max > travel
        # Ranges that differ from joint to joint (an iiwa's +-120 and +-170 deg) fail the
        # four numbers far from every limit. Each joint's place in its own range, -1..1:
        # inside 1 - travel / (the narrowest half range) it is more than ``travel`` from
        # both of its bounds, so the same test holds joint by joint.
        u = self._u
        np.subtract(q, self._centre, out=u)
        u *= self._inv_half
        ul = u.tolist()
        inside = 1.0 - travel * self._inv_half_min
        return max(ul) < inside and -min(ul) < inside

    def _refresh_null(self, jac: FloatArray) -> None:
        try:
            x = np.linalg.solve(jac[:, :6], -jac[:, 6])
            v = np.append(x, 1.0)
        except np.linalg.LinAlgError:  # the first six columns singular: the general way
            v = np.linalg.svd(jac)[2][-1]
        self._null[:] = v / np.linalg.norm(v)
