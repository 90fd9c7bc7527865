"""The controller's joint shaping (issue 10): a posture in the null space, limits kept."""

from __future__ import annotations

import numpy as np

from runtime.joint_shaping import LIMIT_MARGIN_RAD, POSTURE_GAIN_PER_S, JointShaping

PERIOD = 0.001
INF = np.full(7, np.inf)


def _jacobian() -> np.ndarray:
    return np.random.default_rng(3).standard_normal((6, 7))


def test_the_posture_moves_only_in_the_null_space_towards_home() -> None:
    """Off home in the null space, the shaped command leaves the flange still (J qdot = 0)
    and brings the joints back at the posture gain."""
    jac = _jacobian()
    null = np.linalg.svd(jac)[2][-1]
    home = np.zeros(7)
    q = home + 0.1 * null
    shaping = JointShaping(-INF, INF, home, PERIOD)
    qdot = np.zeros(7)
    shaping.apply(qdot, q, jac)
    assert np.allclose(jac @ qdot, 0.0, atol=1e-12)
    assert np.isclose(float(null @ qdot), -POSTURE_GAIN_PER_S * 0.1)


def test_a_six_joint_arm_gets_no_posture() -> None:
    jac = _jacobian()[:, :6]
    shaping = JointShaping(-INF[:6], INF[:6], np.zeros(6), PERIOD)
    qdot = np.full(6, 0.3)
    shaping.apply(qdot, np.full(6, 0.5), jac)
    assert np.all(qdot == 0.3)


def test_a_joint_never_ends_a_period_inside_the_margin_of_its_limit() -> None:
    lo, hi = np.full(6, -1.0), np.full(6, 1.0)
    shaping = JointShaping(lo, hi, np.zeros(6), PERIOD)
    q = np.array([0.0, 1.0 - LIMIT_MARGIN_RAD - 1e-4, 1.0, -1.0, 0.0, 0.0])
    qdot = np.array([0.5, 0.5, 0.5, -0.5, -0.5, 0.5])
    shaping.apply(qdot, q, np.zeros((6, 6)))
    assert qdot[0] == 0.5  # far from its limits: untouched
    assert np.isclose(qdot[1], 1e-4 / PERIOD)  # slowed to end at the margin
    assert qdot[2] == 0.0 and qdot[3] == 0.0  # inside the margin: not any further in
    assert qdot[4] == -0.5
    away = np.array([0.0, 0.0, -0.5, 0.5, 0.0, 0.0])
    shaping.apply(away, q, np.zeros((6, 6)))
    assert away[2] == -0.5 and away[3] == 0.5  # moving away from the limit is free


def test_the_clamp_skip_gives_the_same_bits_as_the_clamp() -> None:
    """Far from every limit the clamp is skipped (the UR5e's +-2 pi never bind); near a
    limit it runs. Either way the command is bitwise the one the full clamp gives."""
    rng = np.random.default_rng(7)
    lo, hi = np.full(6, -2 * np.pi), np.full(6, 2 * np.pi)
    skipped = 0
    for _ in range(2000):
        q = rng.uniform(-2 * np.pi, 2 * np.pi, 6) * rng.choice([0.3, 1.0])
        qdot = rng.uniform(-3.2, 3.2, 6) * rng.choice([1.0, 100.0])
        fast, full = qdot.copy(), qdot.copy()
        shaping = JointShaping(lo, hi, np.zeros(6), PERIOD)
        # the executor's bound: the root of qdot . qdot, as the tick computes it
        shaping.apply(fast, q, np.zeros((6, 6)), float(np.sqrt(qdot @ qdot)))
        skipped += shaping.clamp_is_identity(qdot, q)
        shaping.clamp_is_identity = lambda *_: False  # type: ignore[method-assign]
        shaping.apply(full, q, np.zeros((6, 6)))
        assert fast.tobytes() == full.tobytes()
    assert 500 < skipped < 2000  # both branches were taken


def test_the_clamp_skip_leaves_a_non_finite_joint_to_the_clamp() -> None:
    shaping = JointShaping(np.full(6, -1.0), np.full(6, 1.0), np.zeros(6), PERIOD)
    assert not shaping.clamp_is_identity(np.zeros(6), np.array([np.nan, 0, 0, 0, 0, 0]))
    assert not shaping.clamp_is_identity(np.array([np.inf, 0, 0, 0, 0, 0]), np.zeros(6))
    assert shaping.clamp_is_identity(np.zeros(6), np.zeros(6))


def test_the_clamp_skip_is_exact_for_ranges_that_differ_between_joints() -> None:
    """An iiwa's ranges (+-170, +-120, ..., +-175 deg) are tested joint by joint, each in its
    own range: far from every limit skipped, near one run, bitwise the full clamp either way;
    and the skip is taken at a pose the single-range test would refuse (joint 7 at -133 deg,
    past the narrowest joint's -120)."""
    lo = np.radians([-170.0, -120.0, -170.0, -120.0, -170.0, -120.0, -175.0])
    hi = -lo
    rng = np.random.default_rng(11)
    skipped = 0
    for _ in range(2000):
        q = rng.uniform(lo, hi)
        qdot = rng.uniform(-1.0, 1.0, 7) * rng.choice([1.0, 100.0])
        fast, full = qdot.copy(), qdot.copy()
        shaping = JointShaping(lo, hi, q.copy(), PERIOD)
        shaping._redundant = False  # the clamp alone
        shaping.apply(fast, q, np.zeros((6, 7)))
        skipped += shaping.clamp_is_identity(qdot, q)
        shaping.clamp_is_identity = lambda *_: False  # type: ignore[method-assign]
        shaping.apply(full, q, np.zeros((6, 7)))
        assert fast.tobytes() == full.tobytes()
    assert 500 < skipped < 2000
    q = np.radians([-49.9, 55.9, -112.3, 111.4, -62.1, -60.2, -133.0])
    assert JointShaping(lo, hi, q, PERIOD).clamp_is_identity(np.full(7, 0.1), q)
