"""physics.steps_of: the one rule for a duration as whole physics steps."""

from __future__ import annotations

import math

import pytest

from sim import SimError
from sim.physics import steps_of


def test_durations_must_be_whole_numbers_of_steps() -> None:
    assert steps_of(0.004, 0.001, "latency_s") == 4
    assert steps_of(0.0, 0.001, "latency_s") == 0
    with pytest.raises(SimError, match=r"latency_s = 0\.0015 is not a whole number of "
                                       r"timesteps \(0\.001 s\)"):
        steps_of(0.0015, 0.001, "latency_s")
    with pytest.raises(SimError, match=r"latency_s = -0\.002 is not a whole number"):
        steps_of(-0.002, 0.001, "latency_s")


@pytest.mark.parametrize("duration_s", [0.0, math.inf, -math.inf, math.nan, 0.0005])
def test_a_control_period_is_at_least_one_step_and_finite(duration_s: float) -> None:
    """``least=1``: no zero period; an infinite or NaN one is refused, not an OverflowError."""
    with pytest.raises(SimError, match=r"control_period_s = .* is not a whole number"):
        steps_of(duration_s, 0.001, "control_period_s", least=1)
