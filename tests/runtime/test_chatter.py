"""The chatter watch (runtime.chatter): a joint ringing at about the physics rate is seen
within one window; smooth motion, slow oscillation and small jitter are not."""

from __future__ import annotations

import numpy as np

from runtime.chatter import WINDOW_TICKS, chatter_text, find_chatter

T = 0.001


def _feed(q: np.ndarray) -> list[object]:
    """Every whole window of ``q``, as the executor hands them over."""
    starts = range(0, len(q) - WINDOW_TICKS + 1, WINDOW_TICKS)
    return [hit for i in starts if (hit := find_chatter(q[i: i + WINDOW_TICKS], T)) is not None]


def test_a_joint_ringing_every_other_tick_is_named_within_one_window() -> None:
    """Joint 2 alternates +-0.05 rad about a steady motion: 100 rad/s RMS, 14 flips."""
    n = 4 * WINDOW_TICKS
    q = np.outer(np.arange(n) * T, [0.1, 0.2, 0.3])
    q[:, 2] += 0.05 * (-1.0) ** np.arange(n)
    hits = _feed(q)
    assert hits, "the ringing joint was not seen"
    first = hits[0]
    assert first.joint == 2 and first.flips == WINDOW_TICKS - 2  # type: ignore[attr-defined]
    text = chatter_text(first, "wrist_3", T)  # type: ignore[arg-type]
    assert "joint 'wrist_3' chatters" in text and "Hz" in text


def test_smooth_motion_slow_oscillation_and_jitter_are_not_chatter() -> None:
    """1 rad/s ramps, a 20 Hz sine of 1 rad/s amplitude, and 1e-5 rad of every-tick jitter."""
    n = 8 * WINDOW_TICKS
    t = np.arange(n) * T
    q = np.stack([1.0 * t, 1.0 / (2 * np.pi * 20) * np.sin(2 * np.pi * 20 * t),
                  1e-5 * (-1.0) ** np.arange(n)], axis=1)
    assert _feed(q) == []


def _full_test(q: np.ndarray, period_s: float) -> tuple[int, int, float] | None:
    """The watch without its shortcut (the sum of squares over all joints), as written
    before it: the shortcut must never change an answer."""
    from runtime.chatter import MIN_RMS_SPEED_RAD_S, MIN_SIGN_FLIPS
    d = np.diff(q, axis=0)
    flips = np.count_nonzero(d[1:] * d[:-1] < 0.0, axis=0)
    rms = np.sqrt(np.mean(d * d, axis=0)) / period_s
    hit = np.flatnonzero((flips >= MIN_SIGN_FLIPS) & (rms > MIN_RMS_SPEED_RAD_S))
    if not len(hit):
        return None
    j = int(hit[np.argmax(rms[hit])])
    return j, int(flips[j]), float(rms[j])


def test_the_shortcut_gives_the_full_tests_answer_near_its_bound() -> None:
    """2000 windows of ringing joints whose RMS speeds straddle the threshold (and the
    shortcut's bound): the same joint, flips and RMS speed to the bit, or None for both."""
    rng = np.random.default_rng(7)
    for _ in range(2000):
        joints = int(rng.integers(1, 8))
        amp = rng.uniform(0.2, 0.8, joints) * T / 2  # about the threshold's speed
        sign = (-1.0) ** np.arange(WINDOW_TICKS)[:, None] * (rng.random(joints) < 0.5)
        q = np.cumsum(rng.normal(0.0, 1.0, (WINDOW_TICKS, joints)) * amp + sign * amp, axis=0)
        got = find_chatter(q, T)
        want = _full_test(q, T)
        assert (None if got is None else (got.joint, got.flips, got.rms_speed_rad_s)) == want
