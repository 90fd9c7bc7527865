"""What ``assembly-run run`` prints about a tree run, and how ``check`` counts a task.

The element table is pinned as a golden file on hand-made records that hold each case
the table words differently: a believed label, an unplanned one (no trust: "-"), a
doubted one (re-planned), more contact states than are shown, the goal sensed, and a
tree that ended in failure.
"""

from __future__ import annotations

import pytest

import dsl
from snapfit.report import check_text, counted, tree_lines
from tests.golden import assert_golden
from tests.paths import TASKS


def _record(element: str, t0: float, t1: float, label: str, planned: bool, trust: float,
            belief: dict[str, float], **extra: object) -> dict[str, object]:
    return {"element": element, "t_start_s": t0, "t_end_s": t1, "element_end": "threshold",
            "label": label, "planned": planned, "label_probability": trust,
            "label_trust": trust, "belief": belief, **extra}


TREE = {"n_elements": 4, "failure": "the episode limit came before a leaf", "elements": [
    _record("Downward", 0.89, 1.084, "c3", True, 0.992837,
            {"S1": 0.16, "S2": 0.13, "S3": 0.22, "S4": 0.26, "S8": 0.11, "S5": 0.04}),
    _record("Right", 3.587, 5.087, "c10", False, 0.0, {"S4": 1.0},
            replanned=True, replan_reason="unplanned"),
    _record("Left", 7.845, 9.026, "c5", True, 0.0, {"S0": 0.25, "S2": 0.25, "S4": 0.5},
            replanned=True, replan_reason="doubt", element_end="step"),
    _record("Downward", 14.54, 14.916, "c9", True, 0.997954, {"S11": 1.0}, goal_sensed=True),
]}


def test_the_tree_table_has_a_line_per_element(request: pytest.FixtureRequest) -> None:
    """One line per element, in the order they ran, then the tree's failure."""
    lines = tree_lines(TREE)
    assert [ln.split()[0] for ln in lines[1:5]] == ["Downward", "Right", "Left", "Downward"]
    assert_golden("run/tree_elements.txt", "\n".join(lines) + "\n", request)


def test_counts_read_as_words() -> None:
    """1 state, 2 states, 0 warnings: the check summary says the plural only when it is."""
    assert counted(1, "state") == "1 state"
    assert counted(0, "warning") == "0 warnings"
    assert counted(2, "uncertainty coordinate") == "2 uncertainty coordinates"
    task = dsl.load(TASKS / "estop_button.task")
    text = check_text(task, "estop_button.task", 1)
    assert text.endswith(", 1 warning") and "(s)" not in text
    assert f"{len(task.states)} states " in text
