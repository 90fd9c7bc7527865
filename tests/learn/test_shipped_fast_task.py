"""The shipped fast task is exactly what the shipped model makes of the shipped task."""

from __future__ import annotations

from pathlib import Path

import dsl
from dsl import model as m
from dsl.text.writer import write_task
from learn.approach import load_model
from learn.approach_task import apply_profiles

ROOT = Path(__file__).resolve().parents[2]


def test_shipped_fast_task_is_the_model_applied_to_the_task() -> None:
    """Remaking tasks/estop_button_fast.task from tasks/models/approach.json changes nothing."""
    model = load_model(ROOT / "tasks" / "models" / "approach.json")
    assert model["task_file"] == "tasks/estop_button.task"
    made = apply_profiles(dsl.load(ROOT / "tasks" / "estop_button.task"), model,
                          "models/approach.json")
    made = made.model_copy(update={"task": "estop_button_fast"})
    shipped = dsl.load(ROOT / "tasks" / "estop_button_fast.task")
    assert write_task(shipped) == write_task(made)
    assert dsl.load(ROOT / "tasks" / "estop_button_fast.yaml") == shipped
    named = {n for n, s in shipped.states.items() for c in s.constraints.values()
             if isinstance(c, m.VelocityMode) and c.profile == "models/approach.json"}
    assert named == {"slow_z_search", "y_search", "x_search"}
