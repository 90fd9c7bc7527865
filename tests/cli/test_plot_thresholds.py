"""states.png draws each state's thresholds over its band, in the outputs' frame."""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from snapfit.plot import thresholds

ROOT = Path(__file__).resolve().parents[2]


def test_the_thresholds_of_the_shipped_task() -> None:
    """y_search's exit Fy > 3 N and its guard travel(y) < -25 mm are found with their SI
    bounds (the guard marked as a fail_if); approach's abs(error(..)) exits are not drawn
    (no single signal), so it has none."""
    task = dsl.load(ROOT / "tasks" / "estop_button.task")
    found = thresholds(task)
    assert ("Fy", pytest.approx(3.0), False) in found["y_search"]
    assert ("travel(y)", pytest.approx(-0.032), True) in found["y_search"]
    assert ("z", pytest.approx(0.013), False) in found["fast_z_search"]
    assert found["approach"] == []
