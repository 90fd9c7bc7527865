"""Chatter: a joint that oscillates at the physics rate, seen in the measured joint angles.

A servo or impedance gain too stiff for the integration step (a light wrist without
armature) rings at close to the step rate: its angle's tick-to-tick change flips sign every
tick or two, at a speed far above anything commanded. The stability check before the run
(docs/robots.md) catches the gains it can see at home; this watch catches what gets past
it, so that the run stops with the joint named instead of running on (until a force limit,
or for ever).

Nothing runs per tick: every ``WINDOW_TICKS`` ticks the executor hands over the joint
angles of the last ``WINDOW_TICKS`` rows of its trace, and a joint whose change flipped
sign at least ``MIN_SIGN_FLIPS`` times (a period of about 5 ticks or less: 200 Hz and up
at 1 kHz, above any bandwidth the drives are given, at most 80 Hz) with an RMS speed
above ``MIN_RMS_SPEED_RAD_S`` is chattering.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

WINDOW_TICKS = 16
"""Ticks per look [-]: 16 ms at 1 kHz."""
MIN_SIGN_FLIPS = 6
"""Sign flips of a joint's tick-to-tick change within the window (of 14 possible) [-]."""
MIN_RMS_SPEED_RAD_S = 0.5
"""The RMS joint speed [rad/s] over the window below which an oscillation is not chatter
(half the built-in arm's 60 deg/s joint speed limit; chatter seen: ~100 rad/s)."""


@dataclass(frozen=True)
class Chatter:
    """What the watch saw: the joint (its index), its sign flips and its RMS speed."""

    joint: int
    flips: int
    rms_speed_rad_s: float


def find_chatter(q_rad: FloatArray, period_s: float) -> Chatter | None:
    """The chattering joint in ``q_rad`` (rows: consecutive ticks ``period_s`` [s] apart,
    columns: joints), the fastest if several; None if none chatters."""
    d = q_rad[1:] - q_rad[:-1]  # np.diff's values without its Python wrapper (~5 us)
    # Most looks: every joint far below the speed, which one sum of squares shows (a joint's
    # mean square is at most the sum over all joints divided by the ticks): the answer is
    # None without the ~20 us of the full test. The 0.9 keeps that bound strict beyond any
    # rounding; a NaN fails the comparison and goes on to the full test.
    total = float(d.ravel().dot(d.ravel()))
    if total < 0.9 * len(d) * (MIN_RMS_SPEED_RAD_S * period_s) ** 2:
        return None
    flips = np.count_nonzero(d[1:] * d[:-1] < 0.0, axis=0)
    rms = np.sqrt(np.add.reduce(d * d, axis=0) / len(d)) / period_s  # np.mean, same ops
    hit = np.flatnonzero((flips >= MIN_SIGN_FLIPS) & (rms > MIN_RMS_SPEED_RAD_S))
    if not len(hit):
        return None
    j = int(hit[np.argmax(rms[hit])])
    return Chatter(j, int(flips[j]), float(rms[j]))


def chatter_text(c: Chatter, joint_name: str, period_s: float) -> str:
    """The stop's words: which joint, what was seen."""
    window_ms = WINDOW_TICKS * period_s * 1e3
    freq = c.flips / (2 * WINDOW_TICKS * period_s) if c.flips else math.nan
    return (f"joint '{joint_name}' chatters: its angle's change flipped sign {c.flips} "
            f"times in {window_ms:g} ms (about {freq:.0f} Hz) at {c.rms_speed_rad_s:.3g} "
            "rad/s RMS; lower its gain or add armature (docs/robots.md, the stability check)")


__all__ = ["MIN_RMS_SPEED_RAD_S", "WINDOW_TICKS", "Chatter", "chatter_text", "find_chatter"]
