"""--misclassify and --no-replan on a task without a tree: a note that they change
nothing (they were accepted in silence), and none for a task with a tree."""

from __future__ import annotations

import dsl
from snapfit.tree_wiring import tree_options_note
from tests.paths import TASKS


def test_tree_options_on_a_task_without_a_tree_get_a_note() -> None:
    task = dsl.load(TASKS / "estop_button.task")
    assert tree_options_note(task, 0.1, False) == (
        "note: --misclassify and --no-replan are for a task with a tree; 'estop_button' "
        "has none, so they change nothing")
    assert tree_options_note(task, 0.0, False) == (
        "note: --no-replan is for a task with a tree; 'estop_button' has none, so it "
        "changes nothing")
    assert tree_options_note(task, 0.0, True) is None


def test_a_task_with_a_tree_gets_no_note() -> None:
    assert tree_options_note(dsl.load(TASKS / "peg_in_hole.task"), 0.1, False) is None
