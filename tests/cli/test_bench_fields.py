"""``assembly-run bench``'s figures hang together: what each field is made of, not how fast.

Speed itself is a benchmark (no timed test here): these checks hold on any machine.
"""

from __future__ import annotations

from typing import Any

import pytest

from snapfit.bench import bench
from tests.paths import ROOT

ESTOP = ROOT / "tasks" / "estop_button.yaml"


@pytest.fixture(scope="module")
def figures() -> dict[str, Any]:
    return bench(ESTOP, seed=0, repeats=1)


def test_the_run_succeeds_and_every_tick_is_timed(figures: dict[str, Any]) -> None:
    assert figures["run_success"] is True
    assert isinstance(figures["ticks"], int) and figures["ticks"] > 1000


def test_the_period_splits_into_physics_tick_and_the_rest(figures: dict[str, Any]) -> None:
    """The control period's wall time is mj_step (MuJoCo's own timer) + tick + the rest."""
    period = float(figures["run_period_us_mean"])
    parts = [float(figures[k])
             for k in ("run_mjstep_us_mean", "run_tick_us_mean", "run_rest_us_mean")]
    assert parts[0] > 0.0 and parts[1] > 0.0, "MuJoCo's step timer and the tick both count"
    assert sum(parts) == pytest.approx(period, abs=0.05)


def test_the_realtime_factor_is_the_period_over_its_wall_time(figures: dict[str, Any]) -> None:
    """1 ms of simulated time per period: the factor is 1000 us over the mean period."""
    period = float(figures["run_period_us_mean"])
    assert float(figures["realtime_factor"]) == pytest.approx(1000.0 / period, rel=0.01)


def test_the_ratio_is_the_reference_tick_over_the_reference_step(figures: dict[str, Any]
                                                                 ) -> None:
    """tick_over_mjstep is a median of per-pair ratios: near the ratio of the medians."""
    ratio = float(figures["tick_over_mjstep"])
    tick = float(figures["reference_tick_us_median"])
    step = float(figures["reference_mjstep_us_median"])
    assert 0.0 < ratio and ratio == pytest.approx(tick / step, rel=0.25)
