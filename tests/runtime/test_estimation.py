"""The estimators at work in a run (runtime.estimation): chi_u from the start (or from a
paused run's estimate), updates only in the states that name an estimator, each update the
one its filter makes alone, and the trace frame's estimate and std columns kept with it."""

from __future__ import annotations

import numpy as np

from runtime.estimation import Estimation
from runtime.estimator import CoordinateEstimator, Lever, ScalarKalman


def _estimator(name: str, index: int, states: frozenset[int], s: float) -> CoordinateEstimator:
    lever = Lever(np.array([0.0, 0.0, -0.1]), np.array([0.0, 0.0, 1.0]), -1.0)
    return CoordinateEstimator(name, index, states, lever,
                               ScalarKalman(s=s, p=1e-4, q=1e-10, r=1e-6))


class _Arm:
    """Joint velocities and a flange rotation, as a robot gives them: a turn about x that
    says the coordinate is -4 mm (the y residual -1.2 mm/s at 0.3 rad/s)."""

    def __init__(self) -> None:
        self.qdot = np.array([0.01, 0.0288, 0.002, 0.3, 0.0, 0.0])

    def joint_velocities(self) -> np.ndarray:
        return self.qdot

    def flange_rotation(self) -> np.ndarray:
        return np.eye(3)


def _estimation(resumed: dict[str, tuple[float, float]] | None = None
                ) -> tuple[Estimation, np.ndarray, np.ndarray, np.ndarray]:
    """Estimators 'a' (chi_u[2], state 1) and 'b' (chi_u[0], states 1 and 2)."""
    chi_u, chi_u_dot, frame_est = np.full(3, 9.0), np.full(3, 9.0), np.zeros(4)
    arm = _Arm()
    ests = [_estimator("a", 2, frozenset({1}), 0.004), _estimator("b", 0, frozenset({1, 2}),
                                                                  -0.002)]
    est = Estimation(ests, chi_u, chi_u_dot, frame_est, np.eye(6), arm.joint_velocities,
                     arm.flange_rotation, resumed or {})
    return est, chi_u, chi_u_dot, frame_est


def test_the_initial_estimates_are_chi_u_and_in_the_frame_from_the_start() -> None:
    _, chi_u, chi_u_dot, frame = _estimation()
    np.testing.assert_array_equal(chi_u, [-0.002, 9.0, 0.004])  # chi_u[1]: no estimator
    np.testing.assert_array_equal(chi_u_dot, 9.0)  # written by updates only
    np.testing.assert_allclose(frame, [0.004, 0.01, -0.002, 0.01])


def test_a_resumed_run_starts_from_the_paused_estimate_and_its_std() -> None:
    est, chi_u, _, frame = _estimation({"b": (0.003, 0.0005)})
    assert chi_u[0] == 0.003
    assert est.estimators[1].kf.p == 0.0005 ** 2
    np.testing.assert_allclose(frame[2:], [0.003, 0.0005])


def test_only_the_estimators_of_the_state_update_as_their_filters_would() -> None:
    est, chi_u, chi_u_dot, frame = _estimation()
    assert est.enter(0) is False  # no estimator in state 0: the loop skips the tick
    assert est.enter(2) is True
    twin = _estimator("b", 0, frozenset({1, 2}), -0.002)  # the same filter, ticked alone
    for _ in range(5):
        est.tick()
        twin.tick(2, np.array([0.01, 0.0288, 0.002, 0.3, 0.0, 0.0]), np.eye(3))
    b = est.estimators[1]
    assert (b.kf.s, b.kf.p) == (twin.kf.s, twin.kf.p) and b.kf.s != -0.002
    assert chi_u[0] == b.kf.s and chi_u_dot[0] == 0.0
    assert chi_u[2] == 0.004 and chi_u_dot[2] == 9.0  # 'a' does not run in state 2
    np.testing.assert_allclose(frame, [0.004, 0.01, b.kf.s, b.kf.std])
