"""The snap detector's training label, ``sim_truth.snap_time_s`` (sim.truth.SnapClock), is
there for a shallow snap too: with the box 5 mm off in x and turned 3.4 deg, the ridge's pass
deflects the hook only 0.030 rad (0.038-0.043 rad in most runs), and the clock used to arm
only past 0.03 rad, so that run was snapped but had no snap time."""

from __future__ import annotations

from pathlib import Path

import dsl
from snapfit.runner import compile_for_scene, run_episode
from snapfit.sweep.vary import apply_vary, parse_vary

ESTOP = Path(__file__).resolve().parents[2] / "tasks" / "estop_button.task"
WIDE = ['box_x=uniform(-5 mm, 5 mm)', 'box_y=uniform(-5 mm, 5 mm)',
        'box_yaw=uniform(-4 deg, 4 deg)', 'z_u=uniform(-8 mm, 8 mm)']
"""The robustness figure's ranges (README.md), as ``sweep --vary`` gives them."""


def test_a_shallow_snap_has_its_time() -> None:
    task = dsl.load(ESTOP)
    report = run_episode(compile_for_scene(apply_vary(task, parse_vary(WIDE, task))), 1021)
    truth = report.sim_truth
    assert abs(truth["box_dx_m"]) > 0.0049 and abs(truth["box_yaw_rad"]) > 0.059  # the case
    assert truth["snapped"] and truth["snap_time_s"] is not None
    # The label is the snap: inside the push, where the learned test fires a few ms later.
    push = next(s for s in report.result.summary()["states"] if s["name"] == "push")
    assert push["t_start_s"] < truth["snap_time_s"] < push["t_end_s"]
