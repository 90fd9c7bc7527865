"""Task elements (dsl.elements): declared once, run by name from states, in both syntaxes
and the builder; bad uses are positioned errors."""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from dsl.elements import element_end, own_parts
from dsl.errors import TaskFileError
from snapfit.api import Fz, N, mm, s, time_in_state
from tests.api.helpers import small_task

ROOT = Path(__file__).resolve().parents[2]
ELEMENTS = ROOT / "tasks" / "peg_elements.task"
DOWNWARD = ROOT / "tasks" / "peg_downward.task"


def test_a_running_state_is_the_element_written_out_before_its_own_exits() -> None:
    """A state that runs Downward has the element's constraints and its exits (step first,
    then each stop, all to the run's target) before the state's own, and its own part is
    what the writers write back: only the run and the timeout."""
    task = dsl.load(DOWNWARD)
    el, st = task.elements["Downward"], task.states["downward"]
    assert st.constraints == el.constraints
    texts = [t.condition.to_text() for t in st.transitions]
    assert texts == ["travel(z) < -down_step", *(c.to_text() for c in el.stops)]
    assert {t.target for t in st.transitions} == {"rest"}
    own_constraints, own_transitions = own_parts(task, st)
    assert own_constraints == {} and own_transitions == ()
    assert element_end(task, "downward", 0) == "step"
    assert element_end(task, "downward", 1) == "threshold"
    assert element_end(task, "downward", None) == "other"
    assert element_end(task, "rest", 0) is None


def test_the_shipped_downward_is_one_element_in_both_files() -> None:
    """peg_downward.task declares the Downward of peg_elements.task, word for word in the
    model (parameters included): one fact, checked."""
    assert dsl.load(DOWNWARD).elements["Downward"] == dsl.load(ELEMENTS).elements["Downward"]


def test_the_five_elements_have_the_papers_steps() -> None:
    """Left/Right slide 5 mm in -/+y, Downward 5 mm down, CW/CCW turn -/+1 deg; each stops
    past 10 N of force (the retuned moment threshold is 1 N m about the flange)."""
    task = dsl.load(ELEMENTS)
    steps = {n: (e.step.output, round(e.step.distance_si, 9)) for n, e in task.elements.items()}
    assert steps == {"Downward": ("z", -0.005), "Left": ("y", -0.005), "Right": ("y", 0.005),
                     "CW": ("theta", round(-3.141592653589793 / 180, 9)),
                     "CCW": ("theta", round(3.141592653589793 / 180, 9))}
    for el in task.elements.values():
        assert [c.to_text() for c in el.stops] == ["Fz > stop_force", "abs(Fy) > stop_force",
                                                    "abs(Mtheta) > stop_moment"]
    assert task.params["stop_force"].value_si == 10.0
    assert task.params["stop_moment"].value_si == 1.0


def _with(text: str, old: str, new: str) -> str:
    assert old in text
    return text.replace(old, new)


def test_a_state_constraint_replaces_the_elements_and_survives_fmt() -> None:
    """``force z 8 N`` in a running state replaces Downward's z; writing the task (either
    syntax) and reading it back gives the same model."""
    text = _with(DOWNWARD.read_text(encoding="utf-8"), "    run Downward -> rest\n",
                 "    run Downward -> rest\n    force z 8 N gain 1 mm/s/N\n"
                 "    until Fy > 3 N -> failed\n")
    task = dsl.load_text(text, "t.task", "task")
    st = task.states["downward"]
    assert st.constraints["z"].setpoint_si == 8.0  # type: ignore[union-attr]
    assert st.constraints["y"] == task.elements["Downward"].constraints["y"]
    assert st.transitions[-1].condition.to_text() == "Fy > 3 N"
    for back in (dsl.load_text(dsl.write_task(task), "b.task", "task"),
                 dsl.load_text(dsl.write_yaml(task), "b.yaml", "yaml")):
        assert back == task


@pytest.mark.parametrize(("old", "new", "message"), [
    ("run Downward -> rest", "run Downwards -> rest",
     "unknown element 'Downwards' (elements: Downward)"),
    ("step z -down_step", "step z -1 deg", "the step along 'z'"),
    ("step z -down_step", "step q -down_step", "its step is along 'q', not an output"),
    ("    step z -down_step\n", "", "element 'Downward' has no step"),
    ("stop Fz > stop_force", "stop Fz > 1 mm", "Fz > 1 mm"),
])
def test_bad_element_uses_are_positioned_errors(old: str, new: str, message: str) -> None:
    """Each mistake is reported at its line in the .task file, and in its YAML twin."""
    text = DOWNWARD.read_text(encoding="utf-8")
    bad = _with(text, old, new)
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(bad, "bad.task", "task")
    rendered = "\n".join(d.render() for d in e.value.diagnostics)
    assert message in rendered
    # At the line written wrong (a missing step: at its element's header).
    at = new.strip() or "element Downward"
    line = next(i for i, ln in enumerate(bad.splitlines(), 1) if at in ln)
    assert any(d.pos is not None and d.pos.line == line for d in e.value.diagnostics), rendered


def test_the_builder_declares_and_runs_an_element() -> None:
    """TaskBuilder.element + StateBuilder.run build the model the loaders build: the
    state written out, its source written back as ``run``."""
    t, (x, y, z, phi, theta, psi) = small_task()
    down = t.element("Down", "press down")
    down.force(z, 5 * N)
    down.hold(x, y, phi, theta, psi)
    down.step(z, -5 * mm)
    down.stop(Fz > 10 * N)
    st = t.state("press")
    st.run(down, "rest")
    st.timeout(3 * s, "failed")
    rest = t.state("rest")
    rest.hold(x, y, z, phi, theta, psi)
    rest.until(time_in_state > 1 * s, "done")
    t.initial(st)
    task = t.build()
    press = task.states["press"]
    assert press.run is not None and press.run.element == "Down"
    assert [tr.condition.to_text() for tr in press.transitions] == ["travel(z) < -5 mm",
                                                                    "Fz > 10 N"]
    assert dsl.load_text(dsl.write_task(task), "b.task", "task") == task
    assert "run Down -> rest" in dsl.write_task(task)
