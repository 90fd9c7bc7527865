"""The transition table's last line: the goal test, or why there is none.

A model learned from too few trials has no goal test (learn.goal_check needs 2 x FOLDS
finished trials, FOLDS in the goal and FOLDS not) and the printout said nothing of it,
though docs/observation.md says the goal test is printed last.
"""

from __future__ import annotations

from dsl.observation_model import load
from learn.goal_check import FOLDS
from snapfit.observation_report import transition_table_text
from tests.paths import TASK_MODELS


def test_a_model_without_a_goal_test_says_so_last() -> None:
    """The shipped model has none (it holds the force channels only, learned before the
    goal test): the last line says so, and how to get one."""
    model = load(TASK_MODELS / "peg_observation.json")
    assert model.goal_check is None
    last = transition_table_text(model).split("\n")[-1]
    assert last.startswith(f"no goal test: it is fitted from at least {2 * FOLDS} finished "
                           f"trials with {FOLDS} or more in S18")
