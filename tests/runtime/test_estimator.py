"""The grasp estimator: the scalar Kalman filter, its measurement model, against references.

- the filter equals filterpy's KalmanFilter (an independent implementation) on the same
  measurement series, step by step, estimate and variance;
- the measurement model, fed the twist that the solver's own chain (solver/chain.py) gives
  for a turn about the pinned tip, recovers the chain's true ``z_u`` (sign and frame);
- gating, skipping without rotation, and inactive states leave the estimate alone.
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any

import numpy as np
import pytest
from filterpy.kalman import KalmanFilter

from dsl.estimators import Estimator
from runtime.estimator import (
    MIN_RATE_RAD_S,
    CoordinateEstimator,
    Lever,
    ScalarKalman,
    lever_of,
)
from solver.chain import build_chain, chain_functions
from tests.solver.chains import estop_chain


def _series(n: int, seed: int) -> tuple[np.ndarray, np.ndarray, float]:
    """Turning rates C [rad/s] (some tiny), measurements m = C s + n [m/s], and s [m]."""
    rng = np.random.default_rng(seed)
    s_true = -0.00416
    c = 0.26 * np.sin(np.linspace(0.0, 6.0, n)) + rng.normal(0.0, 0.01, n)
    m = c * s_true + rng.normal(0.0, 0.002, n)
    return c, m, s_true


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_filter_equals_filterpy_on_one_series(seed: int) -> None:
    """Same Q, R, prior and measurements: the same estimate and variance at every step."""
    c, m, _ = _series(600, seed)
    q, r = (1e-6) ** 2, 0.002 ** 2
    ours = ScalarKalman(s=0.003, p=0.005 ** 2, q=q, r=r)
    ref = KalmanFilter(dim_x=1, dim_z=1)
    ref.x = np.array([[0.003]])
    ref.P = np.array([[0.005 ** 2]])
    ref.F = np.array([[1.0]])
    ref.Q = np.array([[q]])
    ref.R = np.array([[r]])
    for ck, mk in zip(c, m, strict=True):
        ours.predict()
        ref.predict()
        if abs(ck) >= MIN_RATE_RAD_S:
            ours.update(float(mk), float(ck))
            ref.update(np.array([[mk]]), H=np.array([[ck]]))
        assert ours.s == pytest.approx(float(ref.x[0, 0]), rel=1e-9, abs=1e-15)
        assert ours.p == pytest.approx(float(ref.P[0, 0]), rel=1e-9, abs=1e-18)


def test_filter_converges_and_its_std_is_honest() -> None:
    """Over many noisy measurements the estimate lands within 3 std of the truth."""
    c, m, s_true = _series(3000, 4)
    kf = ScalarKalman(s=0.0, p=0.01 ** 2, q=0.0, r=0.002 ** 2)
    for ck, mk in zip(c, m, strict=True):
        kf.predict()
        if abs(ck) >= MIN_RATE_RAD_S:
            kf.update(float(mk), float(ck))
    assert kf.std < 0.2e-3
    assert abs(kf.s - s_true) < 3 * kf.std


def test_gate_refuses_an_outlier() -> None:
    """An innovation beyond the gate changes nothing; without the gate it would."""
    kf = ScalarKalman(s=0.0, p=1e-8, q=0.0, r=1e-6)
    assert not kf.update(1.0, 0.26, gate=3.0)
    assert (kf.s, kf.p) == (0.0, 1e-8)
    assert kf.update(1.0, 0.26)
    assert kf.s != 0.0


def _estimator(states: frozenset[int], initial_m: float = 0.0) -> CoordinateEstimator:
    est = Estimator(coordinate="z_u", process_noise_m=1e-6, measurement_noise_m_s=1e-3,
                    initial_m=initial_m, initial_std_m=0.005, states=("s",))
    return CoordinateEstimator(
        name="grasp", index=0, states=states, lever=lever_of(estop_chain(0.1), "z_u"),
        kf=ScalarKalman(s=est.initial_m, p=est.initial_std_m ** 2,
                        q=est.process_noise_m ** 2, r=est.measurement_noise_m_s ** 2))


@cache
def _chain_fns() -> dict[str, Any]:
    return chain_functions(build_chain("switch", estop_chain(0.1)))


def _turn_about_tip(z_u: float, psi: float, psidot: float) -> tuple[np.ndarray, np.ndarray]:
    """The flange's twist (world = slot axes) and rotation while the tool turns about the
    pinned tip at ``psidot``: J_f's psi column of the solver's chain, at the true z_u."""
    fns = _chain_fns()
    chi_f = np.array([0.001, -0.002, -0.004, 0.0, 0.0, psi])
    rot, _ = fns["pose"](chi_f, [z_u])
    twist = np.array(fns["j_f"](chi_f, [z_u]))[:, 5] * psidot
    return twist, np.array(rot)


@pytest.mark.parametrize("z_u", [-0.00416, 0.0, 0.0071])
def test_measurement_model_recovers_the_chains_z_u(z_u: float) -> None:
    """Noise-free turns about the tip (the chain's own kinematics): the estimate is z_u."""
    est = _estimator(frozenset({0}), initial_m=0.004)
    for k in range(600):
        psi = math.radians(12.0) - k * 1e-3 * math.radians(15.0)
        twist, rot = _turn_about_tip(z_u, psi, -math.radians(15.0))
        est.tick(0, twist, rot)
    # The prior (4 mm, std 5 mm) keeps a pull of ~0.3 % of its distance: < 10 um here.
    assert est.kf.s == pytest.approx(z_u, abs=2e-5)
    assert est.rate_m_s == 0.0  # the grasp does not move: chi_u_dot stays zero


def test_no_update_outside_its_states_or_without_turning() -> None:
    """In a state it does not name, or with the tool not turning, nothing changes."""
    est = _estimator(frozenset({1}), initial_m=0.002)
    twist, rot = _turn_about_tip(-0.004, 0.1, -0.26)
    est.tick(0, twist, rot)
    assert (est.kf.s, est.kf.p) == (0.002, 0.005 ** 2)
    still, rot = _turn_about_tip(-0.004, 0.1, 0.0)
    still[0:3] += [0.01, 0.0, 0.0]  # sliding, not turning: no information on z_u
    est.tick(1, still, rot)
    assert est.kf.s == 0.002


def test_lever_of_the_estop_chain() -> None:
    """z_u translates the flange along -z of the tip, 100 mm of fixed tool before it."""
    lev = lever_of(estop_chain(0.1), "z_u")
    assert lev.sign == -1.0
    assert list(lev.axis) == [0.0, 0.0, 1.0]
    assert list(lev.d0) == pytest.approx([0.0, 0.0, -0.1])


def _reference_tick(est: CoordinateEstimator, twist_w: np.ndarray, r_w_o2: np.ndarray) -> None:
    """The measurement update written with numpy's cross products (as it was before the
    per-tick cost was cut): the filter must end bitwise where this one does."""
    kf, lev = est.kf, est.lever
    kf.predict()
    w, v = twist_w[3:6] @ r_w_o2, twist_w[0:3] @ r_w_o2
    c_vec = lev.sign * np.cross(w, lev.axis)
    resid = v - np.cross(w, lev.d0)
    for i in range(3):
        if abs(float(c_vec[i])) >= MIN_RATE_RAD_S:
            kf.update(float(resid[i]), float(c_vec[i]), 3.0)


def test_the_update_is_bitwise_that_of_numpys_cross_products() -> None:
    """Random twists and rotations, a lever on each axis and both signs: the estimate and
    the variance of every tick are the same floats as with np.cross."""
    rng = np.random.default_rng(11)
    for trial in range(60):
        axis = np.zeros(3)
        axis[trial % 3] = 1.0
        lev = Lever(rng.normal(0.0, 0.1, 3), axis, float(rng.choice([-1.0, 1.0])))
        fast, slow = (CoordinateEstimator("g", 0, frozenset({0}), lev,
                                          ScalarKalman(s=0.004, p=1e-4, q=1e-10, r=1e-6))
                      for _ in range(2))
        for _ in range(30):
            twist = rng.normal(0.0, 1.0, 6) * rng.choice([0.01, 0.3])
            rot = np.linalg.qr(rng.normal(size=(3, 3)))[0]
            fast.tick(0, twist, rot)
            _reference_tick(slow, twist, rot)
            assert (fast.kf.s, fast.kf.p) == (slow.kf.s, slow.kf.p)
