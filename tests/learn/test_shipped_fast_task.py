"""The shipped fast task is exactly what the shipped model makes of the fast design without
its profiles, and the documented command that strips them makes that design."""

from __future__ import annotations

import re
from pathlib import Path

import dsl
from dsl import model as m
from dsl.control_modes import VelocityMode
from dsl.text.writer import write_task
from learn.approach import load_model
from learn.approach_task import apply_profiles
from tests.paths import beside_task_models

ROOT = Path(__file__).resolve().parents[2]
FAST = ROOT / "tasks" / "estop_button_fast.task"
PROFILED = {"slow_z_search", "y_search", "drop"}


def _without_profiles(task: m.Task) -> m.Task:
    """``task`` with every ``profile`` clause removed, nothing else changed."""
    states = {}
    for name, s in task.states.items():
        plain = {o: c.model_copy(update={"profile": None, "profile_pos": None})
                 if isinstance(c, VelocityMode) and c.profile else c
                 for o, c in s.constraints.items()}
        states[name] = s.model_copy(update={"constraints": plain})
    return task.model_copy(update={"states": states})


def test_shipped_fast_task_is_the_model_applied_to_its_plain_design() -> None:
    """Remaking tasks/estop_button_fast.task from tasks/models/approach.json and the fast
    design without its profiles changes nothing; the YAML twin reads the same."""
    model = load_model(ROOT / "tasks" / "models" / "approach.json")
    shipped = dsl.load(FAST)
    made = apply_profiles(_without_profiles(shipped), model, "models/approach.json")
    assert write_task(shipped) == write_task(made)
    assert dsl.load(FAST.with_suffix(".yaml")) == shipped
    named = {n for n, s in shipped.states.items() for c in s.constraints.values()
             if isinstance(c, VelocityMode) and c.profile == "models/approach.json"}
    assert named == PROFILED
    assert set(model["settings"]["searches"]) == PROFILED | {"x_search"}  # no fast phase


def test_the_documented_strip_command_makes_the_plain_design(tmp_path: Path) -> None:
    """docs/approach.md's `sed` (the strict figure's task: the same file without its
    profiles) reads as the shipped task with no profile, under its own name."""
    text = FAST.read_text(encoding="utf-8")
    stripped = re.sub(r'^task estop_button_fast ', 'task estop_button_fast_plain ',
                      text.replace(' profile "models/approach.json"', ''), flags=re.M)
    assert "profile" not in stripped.split("\ntask ", 1)[1]
    path = beside_task_models(tmp_path) / "estop_button_fast_plain.task"
    path.write_text(stripped, encoding="utf-8")
    plain = dsl.load(path)
    assert plain.task == "estop_button_fast_plain"
    expected = _without_profiles(dsl.load(FAST)).model_copy(
        update={"task": "estop_button_fast_plain"})
    assert write_task(plain) == write_task(expected)
    docs = (ROOT / "docs" / "approach.md").read_text(encoding="utf-8")
    assert ("sed -e 's/ profile \"models\\/approach.json\"//' "
            "-e 's/^task estop_button_fast /task estop_button_fast_plain /'") in docs
