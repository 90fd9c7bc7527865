"""Estimating an uncertainty coordinate while the tool turns in contact: a scalar Kalman filter.

The method (docs/language.md, "Estimators"). The grasp offset ``s`` (``z_u`` of the e-stop
chain) is a translation of the flange ``o2`` from the tool tip ``f2`` along a tip axis
``a``, with sign ``sigma``: ``p_o2 - p_f2 = R (d0 + sigma s a)`` where ``d0`` is the link's
known part (its fixed translations) and ``R`` the flange's rotation (the link has no
rotation, so tip axes are flange axes). While force control keeps the tip in contact, the
tip does not move, so the flange's velocity is that of a rotation about the tip:

    v = w x (d0 + sigma s a)        (flange axes; w the angular velocity, v the linear)

so the residual ``r = v - w x d0`` is linear in ``s``: ``r = C s + n`` with
``C = sigma (w x a)``. For the e-stop chain (``a`` = tip z, ``sigma = -1``, ``d0`` =
-100 mm along z) and a turn about the tip's x axis at ``psidot``, the y row reads
``m = v_y - 0.1 m * psidot = psidot * z_u``: ``C = psidot``. (The slot's y axis is the tip's
-y after the chain's 180 deg roll, so in slot axes the same row is ``-psidot * z_u``.)
With the wrong estimate the controller turns the flange about the wrong point; the
contact force pushes it back, and that sideways motion is what the filter sees.

Each component of ``r`` across ``a`` is one scalar measurement; a component whose ``|C|``
is below :data:`MIN_RATE_RAD_S` carries no information (the tool is not turning about
that axis) and is skipped. Between measurements the coordinate is a random walk.

Units: the estimate [m], its variance [m^2], ``Q`` [m^2 per control period], ``R``
[(m/s)^2], ``C`` [rad/s], ``m`` [m/s].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from dsl.chains import Chain, Fixed, Translate
from dsl.estimators import Estimator
from dsl.model import Task

MIN_RATE_RAD_S = math.radians(1.0)
"""Below this turning rate [rad/s] a measurement row is skipped (``C`` too small to tell)."""

GATE_SIGMAS = 3.0
"""A measurement whose innovation is beyond this many of its own standard deviations
(``sqrt(S)``) is not folded in: an impact or a slip breaks the pinned-tip model for a few
ticks, and one such sample would throw the estimate (and, through ``chi_u_dot``, the arm)."""

_AXES = {"x": 0, "y": 1, "z": 2}


@dataclass
class ScalarKalman:
    """The standard scalar Kalman filter of a random walk: ``A = 1``, ``m = C s + n``.

    ``s``: estimate; ``p``: its variance; ``q``: process noise variance per step; ``r``:
    measurement noise variance. Units are the caller's (here m, m^2, m^2, (m/s)^2).
    """

    s: float
    p: float
    q: float
    r: float

    def predict(self) -> None:
        """``s(k|k-1) = s(k-1|k-1)``, ``P(k|k-1) = P + Q``."""
        self.p += self.q

    def update(self, m: float, c: float, gate: float = math.inf) -> bool:
        """Fold in one measurement ``m`` with output gain ``c``; False when it was gated out.

        gate: the largest accepted ``|innovation| / sqrt(S)`` (no gate by default).
        """
        innovation = m - c * self.s
        s_var = c * self.p * c + self.r
        if innovation * innovation > gate * gate * s_var:
            return False
        k = self.p * c / s_var
        self.s += k * innovation
        self.p = (1.0 - k * c) * self.p
        return True

    @property
    def std(self) -> float:
        return math.sqrt(self.p)


@dataclass(frozen=True)
class Lever:
    """Where the coordinate sits in its chain's ``f2_o2`` link, in flange axes.

    ``d0``: the link's known translation [m]; ``axis``: unit vector of the coordinate's
    translation; ``sign``: its sign in the link (``translate z=-z_u`` gives -1).
    """

    d0: np.ndarray
    axis: np.ndarray
    sign: float


def lever_of(chain: Chain, coordinate: str) -> Lever:
    """The lever of ``coordinate`` in ``chain.f2_o2`` (checked by ``dsl.estimator_checks``)."""
    d0 = np.zeros(3)
    axis = np.zeros(3)
    sign = 0.0
    for t in chain.f2_o2:
        if isinstance(t, Fixed):
            d0 += np.asarray(t.xyz_m)
        elif isinstance(t, Translate):
            for a in t.axes:
                if a.coord == coordinate:
                    axis[_AXES[a.axis]] = 1.0
                    sign = float(a.sign)
    if sign == 0.0:
        raise ValueError(f"'{coordinate}' is not translated in the f2_o2 link of the chain")
    return Lever(d0, axis, sign)


@dataclass
class CoordinateEstimator:
    """One declared estimator at run time: its filter, its lever, where it runs.

    ``index``: the coordinate's place in the tick's ``chi_u``; ``states``: indices of the
    states it updates in.
    """

    name: str
    index: int
    states: frozenset[int]
    lever: Lever
    kf: ScalarKalman
    rate_m_s: float = 0.0
    """The filter's estimate of the coordinate's rate [m/s], the tick's ``chi_u_dot``: zero,
    as the model is a random walk (the grasp does not move). The estimate's own corrections
    are not a motion of the grasp: fed as ``chi_u_dot`` (their rate over a tick), the
    ``J_u`` term moves the real tip by each correction, into the contact (measured on the
    shipped task: 7 of seeds 0-7 stopped at the 60 N limit in ``estimate_grasp``)."""
    _w: np.ndarray = field(default_factory=lambda: np.zeros(3))
    _v: np.ndarray = field(default_factory=lambda: np.zeros(3))
    _lever_floats: tuple[float, tuple[float, ...], tuple[float, ...]] = field(init=False)

    def __post_init__(self) -> None:
        lev = self.lever
        self._lever_floats = (float(lev.sign), tuple(lev.axis.tolist()), tuple(lev.d0.tolist()))

    def tick(self, state: int, twist_w: np.ndarray, r_w_o2: np.ndarray) -> None:
        """One control period: predict, and in an active state fold in the measurement.

        twist_w: the flange's measured twist (linear [m/s], angular [rad/s]) in world axes;
        r_w_o2: the flange's rotation in world (columns = flange axes).
        """
        if state in self.states:
            kf = self.kf
            kf.predict()
            np.matmul(twist_w[3:6], r_w_o2, out=self._w)  # R^T w: flange axes
            np.matmul(twist_w[0:3], r_w_o2, out=self._v)
            # The two cross products in Python floats, as np.cross computes each component
            # (a1 b2 - a2 b1, ...; the same IEEE operations, so the same bits): np.cross's
            # Python wrapper costs ~8 us a call, this whole update about 3 us.
            w0, w1, w2 = self._w.tolist()
            v0, v1, v2 = self._v.tolist()
            sign, (a0, a1, a2), (d0, d1, d2) = self._lever_floats
            c_vec = (sign * (w1 * a2 - w2 * a1), sign * (w2 * a0 - w0 * a2),
                     sign * (w0 * a1 - w1 * a0))
            resid = (v0 - (w1 * d2 - w2 * d1), v1 - (w2 * d0 - w0 * d2),
                     v2 - (w0 * d1 - w1 * d0))
            for c, m in zip(c_vec, resid, strict=True):
                if abs(c) >= MIN_RATE_RAD_S:
                    kf.update(m, c, GATE_SIGMAS)


def build_estimators(task: Task, uncertainty_names: tuple[str, ...],
                     state_names: tuple[str, ...]) -> list[CoordinateEstimator]:
    """The run-time estimators of a checked task, in declaration order."""
    out = []
    for name, est in task.estimators.items():
        chain = next(c for c in task.chains.values()
                     if est.coordinate in c.uncertainty_coords())
        out.append(CoordinateEstimator(
            name=name,
            index=uncertainty_names.index(est.coordinate),
            states=frozenset(state_names.index(s) for s in est.states),
            lever=lever_of(chain, est.coordinate),
            kf=_filter(est),
        ))
    return out


def _filter(est: Estimator) -> ScalarKalman:
    return ScalarKalman(s=est.initial_m, p=est.initial_std_m ** 2,
                        q=est.process_noise_m ** 2, r=est.measurement_noise_m_s ** 2)


__all__ = ["GATE_SIGMAS", "MIN_RATE_RAD_S", "CoordinateEstimator", "Lever", "ScalarKalman",
           "build_estimators", "lever_of"]
