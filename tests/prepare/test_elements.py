"""The five task elements as plain states: each loads as a valid state of the peg task, and
each stop maps back to its end reason."""

from __future__ import annotations

import re
from typing import Any

import pytest

import dsl
from snapfit.prepare.elements import (
    ELEMENTS,
    TIMEOUT_REASON,
    UnknownElementError,
    element,
    element_state,
    end_reason,
)
from snapfit.prepare.recipes import RECIPES, TRIAL_STATE, states_text
from snapfit.prepare.session import header_text
from tests.paths import TASKS

PEG_TASK = TASKS / "peg_downward.task"


def test_the_five_elements_of_the_paper() -> None:
    assert list(ELEMENTS) == ["Left", "Right", "Downward", "CW", "CCW"]
    for el in ELEMENTS.values():
        assert [s.reason for s in el.stops] == ["step", "Fz", "Fy", "Mtheta"]


def test_downward_is_the_shipped_tasks_state() -> None:
    """The element and tasks/peg_downward.task's state 'downward' give one constraint set and
    one set of stop conditions (the file goes to 'rest', the element to its target)."""
    shipped = dsl.load(PEG_TASK).states["downward"]
    _, header = header_text(PEG_TASK)
    task = dsl.load_text(header + "\n" + states_text(RECIPES["S0"], "Downward"), "t.task",
                         "task")
    ours = task.states[TRIAL_STATE]
    def values(constraints: dict[str, Any]) -> dict[str, Any]:  # the file names parameters
        return {k: c.model_dump(exclude={"param_exprs"}) for k, c in constraints.items()}

    def written_out(condition: str) -> str:  # each parameter replaced by its value
        for name, param in params.items():
            condition = re.sub(rf"\b{name}\b", param.text, condition)
        return condition

    params = dsl.load(PEG_TASK).params
    assert values(ours.constraints) == values(shipped.constraints)
    assert [t.condition.to_text() for t in ours.transitions] == [
        written_out(t.condition.to_text()) for t in shipped.transitions]


@pytest.mark.parametrize("name", list(ELEMENTS))
def test_each_element_loads_as_a_state(name: str) -> None:
    """The generated trial task of each element is a valid task (checks, units, all six
    outputs constrained), its stops each an 'until' to the rest."""
    _, header = header_text(PEG_TASK)
    task = dsl.load_text(header + "\n" + states_text(RECIPES["S9"], name), "t.task", "task")
    st = task.states[TRIAL_STATE]
    assert set(st.constraints) == {"x", "y", "z", "phi", "psi", "theta"}
    assert {t.target for t in st.transitions} == {"after"}
    assert st.timeout is not None and st.timeout.target == "after"


def test_end_reasons_from_the_exit_text() -> None:
    left = element("Left")
    assert end_reason(left, "travel(y) < -5 mm") == "step"
    assert end_reason(left, "Fz > 10 N") == "Fz"
    assert end_reason(left, "abs(Mtheta) > 1 N m") == "Mtheta"
    assert end_reason(left, "timeout 1.5 s") == TIMEOUT_REASON
    with pytest.raises(UnknownElementError, match="none of its stops"):
        end_reason(left, "travel(y) > 5 mm")  # Right's step, not Left's
    with pytest.raises(UnknownElementError, match="elements are Left, Right"):
        element("Up")


def test_state_text_names_every_stop() -> None:
    text = element_state(element("CW"), "cw_1", "rest_1")
    assert "move theta at -2 deg/s" in text
    assert "until travel(theta) < -1 deg -> rest_1" in text
    assert "timeout 1.5 s -> rest_1" in text
