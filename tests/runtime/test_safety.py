"""The safety limits (runtime.safety): which limit a tick's magnitudes pass, in which order,
the peaks kept on the way, and the chatter look every WINDOW_TICKS ticks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from runtime.chatter import MIN_RMS_SPEED_RAD_S, WINDOW_TICKS
from runtime.safety import SINGULARITY_COS, SafetyMonitor
from runtime.trace import Trace, TraceLayout

T = 0.001
JOINTS = ("j0", "j1", "j2")
OK_COS = 1.0  # a rotation far from its singularity


def _monitor(raw: np.ndarray, trace: Trace | None = None) -> SafetyMonitor:
    """Limits 20 N, 2 N m filtered and 50 N, 4 N m raw; ``raw`` is the raw wrench read."""
    trace = trace or Trace(TraceLayout(len(JOINTS), ("z",), (False,)), ("s",))
    return SafetyMonitor(max_force_n=20.0, max_torque_nm=2.0, max_raw_force_n=50.0,
                         max_raw_torque_nm=4.0, wrench_raw=lambda: raw, trace=trace,
                         cols_q=trace.slices["q"], joints=JOINTS, period_s=T)


def test_within_every_limit_nothing_is_passed_and_the_peaks_are_kept() -> None:
    raw = np.array([3.0, 4.0, 0.0, 0.0, 0.0, 1.0])
    m = _monitor(raw)
    assert m.check(OK_COS, 10.0, 1.0, 0.1) is None
    assert m.check(OK_COS, 12.0, 0.5, 0.1) is None
    raw[:] = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
    assert m.check(OK_COS, 11.0, 1.5, 0.1) is None
    assert (m.peak_force, m.peak_torque) == (12.0, 1.5)
    assert (m.peak_raw_force, m.peak_raw_torque) == (5.0, 1.0)  # |(3, 4, 0)|, |(0, 0, 1)|


@pytest.mark.parametrize(("force", "torque", "raw", "limit", "measured", "unit"), [
    (25.0, 3.0, 60.0, "max_force", 25.0, "N"),          # the filtered force first
    (10.0, 3.0, 60.0, "max_torque", 3.0, "N m"),        # then the filtered torque
    (10.0, 1.0, 60.0, "max_raw_force", 60.0, "N"),      # then the unfiltered wrench
])
def test_the_first_limit_passed_is_named_with_its_value(
        force: float, torque: float, raw: float, limit: str, measured: float,
        unit: str) -> None:
    m = _monitor(np.array([0.0, 0.0, raw, 0.0, 0.0, 5.0]))
    breach = m.check(OK_COS, force, torque, 0.1)
    assert breach is not None
    assert breach[0] == limit and breach[1] == pytest.approx(measured) and breach[3] == unit
    assert m.peak_raw_torque == 5.0  # the peaks are kept on the tick of a stop too


def test_an_impact_seen_only_in_the_raw_torque_stops_the_robot() -> None:
    m = _monitor(np.array([0.0, 0.0, 0.0, 3.0, 4.0, 0.0]))  # |m| = 5 N m > 4 N m
    assert m.check(OK_COS, 1.0, 0.1, 0.1) == ("max_raw_torque", 5.0, 4.0, "N m", "")


def test_a_value_not_finite_is_divergence_before_any_limit() -> None:
    m = _monitor(np.array([0.0, 0.0, 100.0, 0.0, 0.0, 0.0]))
    breach = m.check(OK_COS, 30.0, 1.0, math.inf)
    assert breach is not None and breach[0] == "diverged" and math.isnan(breach[1])


def test_near_the_euler_singularity_the_angle_is_reported_in_degrees() -> None:
    m = _monitor(np.zeros(6))
    assert m.check(SINGULARITY_COS + 1e-9, 1.0, 0.1, 0.1) is None
    breach = m.check(math.cos(math.radians(87.0)), 1.0, 0.1, 0.1)
    assert breach is not None and breach[:4] == ("euler_singularity", pytest.approx(87.0),
                                                 85.0, "deg")


def test_a_ringing_joint_in_the_trace_is_named_after_a_window_of_ticks() -> None:
    """Joint 1 alternates +-0.05 rad in the trace's q columns: no stop until the window's
    last tick, then 'chatter' with the joint's name; a smooth trace never stops."""
    for ringing in (True, False):
        trace = Trace(TraceLayout(len(JOINTS), ("z",), (False,)), ("s",))
        m = _monitor(np.zeros(6), trace)
        cols = trace.slices["q"]
        breaches = []
        for k in range(WINDOW_TICKS):
            row = trace.next_row()
            row[cols] = [0.1 * k * T, 0.05 * (-1.0) ** k if ringing else 0.0, 0.0]
            breaches.append(m.check(OK_COS, 1.0, 0.1, 0.1))
        assert breaches[:-1] == [None] * (WINDOW_TICKS - 1)
        if ringing:
            last = breaches[-1]
            assert last is not None and last[0] == "chatter" and last[2] == MIN_RMS_SPEED_RAD_S
            assert last[3] == "rad/s" and "'j1'" in last[4]
        else:
            assert breaches[-1] is None
