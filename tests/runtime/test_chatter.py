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
