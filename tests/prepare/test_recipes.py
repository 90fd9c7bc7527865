"""The recipes bring the peg into their contact state, as the ground truth names it.

Each recipe's prefix is run in the simulation (the arm, the scene, the sampled part pose)
and paused on entering the element's state; the truth must name the recipe's state. One
seed each for a set of left-side states and one mirror (about 1 s per run here).
"""

from __future__ import annotations

import pytest

from runtime.run_options import RunOptions
from snapfit.prepare.recipes import RECIPES, TRIAL_STATE, Recipe, _mirror
from snapfit.prepare.session import header_text, trial_seed
from snapfit.prepare.trial import TrialJob
from snapfit.runner import compile_for_scene, run_episode
from tests.prepare.test_elements import PEG_TASK


def _state_reached(state: str, seed: int) -> str:
    _, header = header_text(PEG_TASK)
    task = TrialJob(header, str(PEG_TASK), ()).task(state, "CW")
    report = run_episode(compile_for_scene(task), seed, RunOptions(stop_at=TRIAL_STATE))
    assert report.result.status.value == "paused", report.result.reason
    return str(report.sim_truth["contact_state"])


@pytest.mark.parametrize("state", ["S0", "S1", "S3", "S4", "S7", "S9", "S10", "S12", "S16",
                                   "S19", "S21"])
def test_recipe_reaches_its_state(state: str) -> None:
    assert _state_reached(state, trial_seed(0, state, "CW", 0)) == state


def test_mirrors_negate_offsets_tilts_and_sides() -> None:
    left = Recipe("S7", -1.0, 2.0, (("part_y", "uniform(0.75 mm, 0.85 mm)"),
                                    ("part_theta", "0 deg")), ("Downward", "Left", "CW"))
    right = _mirror(left, "S8")
    assert (right.approach_y_mm, right.approach_theta_deg) == (1.0, -2.0)
    assert dict(right.part) == {"part_y": "uniform(-0.85 mm, -0.75 mm)", "part_theta": "0 deg"}
    assert right.then == ("Downward", "Right", "CCW")
    for s in ("S2", "S4", "S6", "S8", "S11", "S13", "S17", "S20", "S22"):
        left_id = f"S{int(s[1:]) - 1}"
        assert RECIPES[s] == _mirror(RECIPES[left_id], s)


def test_no_recipe_starts_at_the_goal() -> None:
    assert "S18" not in RECIPES
