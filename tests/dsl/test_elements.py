"""Task elements (dsl.elements): declared once, run by name from states, in both syntaxes
and the builder; bad uses are positioned errors."""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from dsl.elements import element_end, own_parts
from dsl.errors import TaskFileError, TaskWarning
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


# Downward without psi: the element leaves it out; with 'free psi', on purpose.
_HOLD = "    hold x phi psi\n    step z -down_step\n"
_LEFT_OUT = _HOLD.replace("hold x phi psi", "hold x phi")
_FREE = _LEFT_OUT.replace("hold x phi\n", "hold x phi\n    free psi\n")


def _downward(body: str) -> str:
    return _with(DOWNWARD.read_text(encoding="utf-8"), _HOLD, body)


def test_an_element_that_leaves_an_output_out_is_warned_of_and_free_silences_it() -> None:
    """Downward without psi: one warning, at the element, with the two ways out, in both
    syntaxes (a tree runs the element with nothing of a state's added, so the element must
    account for every output); 'free psi' says it is meant, and the warning goes."""
    text = _downward(_LEFT_OUT)
    yaml_text = dsl.write_yaml(dsl.load_text(text, "t.task", "task"))
    for src, syntax in ((text, "task"), (yaml_text, "yaml")):
        [w] = dsl.load_with_warnings(src, f"t.{syntax}", syntax)[1]
        assert (w.key_path, w.severity) == ("elements.Downward", "warning")
        assert w.message == ("element 'Downward' gives 'psi' no constraint: nothing holds it, "
                             "so it drifts wherever the other outputs' motions take the tool")
        assert w.hint == ("write 'hold psi' to keep it still, or 'free psi' if that is meant "
                          "(YAML: free: [psi])")
        assert w.pos is not None and w.pos.line == next(
            i for i, ln in enumerate(src.splitlines(), 1) if "Downward" in ln
            and ln.lstrip().startswith(("element Downward", "Downward:")))
    task, warnings = dsl.load_with_warnings(_downward(_FREE), "t.task", "task")
    assert warnings == [] and task.elements["Downward"].free == ("psi",)


def test_an_elements_free_list_is_written_back_by_both_writers() -> None:
    """write_task writes 'free psi' in the element, write_yaml 'free: [psi]'; each reads
    back to the same model, and an element without one writes none (its JSON unchanged)."""
    task = dsl.load_text(_downward(_FREE), "t.task", "task")
    assert "    hold x phi\n    free psi\n    step z -down_step\n" in dsl.write_task(task)
    yaml_text = dsl.write_yaml(task)
    assert "(N m)}}\n    free: [psi]\n    step: {z: -down_step}\n" in yaml_text
    for back in (dsl.load_text(dsl.write_task(task), "b.task", "task"),
                 dsl.load_text(yaml_text, "b.yaml", "yaml")):
        assert back == task
    assert '"free"' not in dsl.to_json(dsl.load(DOWNWARD))


@pytest.mark.parametrize(("body", "says", "word"), [
    (_FREE.replace("free psi", "free pssi"), "unknown output 'pssi' (did you mean 'psi'?)",
     "pssi"),
    (_FREE.replace("free psi", "free psi x"),
     "'x' is both free and constrained in element 'Downward'", "x"),
    (_FREE.replace("free psi", "free psi psi"), "'psi' is named free twice in element "
     "'Downward'", "psi"),
])
def test_bad_free_names_of_an_element_are_errors_at_the_name(body: str, says: str,
                                                             word: str) -> None:
    """A free name that is no output, one the element constrains, or one given twice: at
    the name, in both syntaxes (YAML's message has no 'first at line')."""
    text = _downward(body)
    yaml_text = dsl.write_yaml(dsl.load_text(_downward(_FREE), "t.task", "task")).replace(
        "free: [psi]", "free: [" + body.split("free ")[1].split("\n")[0].replace(" ", ", ")
        + "]")
    for src, syntax in ((text, "task"), (yaml_text, "yaml")):
        with pytest.raises(TaskFileError) as e:
            dsl.load_text(src, f"t.{syntax}", syntax)
        [d] = e.value.diagnostics
        assert d.message.startswith(says), d.message
        assert d.key_path.startswith("elements.Downward.free[")
        assert d.pos is not None and d.source_line[d.pos.col - 1:].startswith(word)


def test_yaml_free_inside_an_elements_constraints_says_where_free_goes() -> None:
    """'psi: free' in an element's constraints names the element's 'free' list."""
    yaml_text = dsl.write_yaml(dsl.load_text(_downward(_FREE), "t.task", "task"))
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(yaml_text.replace("    free: [psi]\n    step",
                                        "      psi: free\n    step"), "t.yaml", "yaml")
    [d] = e.value.diagnostics
    assert d.message == ("'free' is not a constraint: an output left free has none; name it "
                         "in the element's 'free' list instead")


def test_the_builder_says_an_elements_free_as_the_files_do() -> None:
    """ElementBuilder.free(): the element's free list, no warning; without it, the
    warning at the element."""
    for say_free in (True, False):
        t, (x, y, z, phi, theta, psi) = small_task()
        down = t.element("Down", "press down")
        down.force(z, 5 * N)
        down.hold(x, y, phi, theta)
        if say_free:
            down.free(psi)
        down.step(z, -5 * mm)
        st = t.state("press")
        st.run(down, "done")
        st.timeout(3 * s, "failed")
        t.initial(st)
        if say_free:
            assert t.build().elements["Down"].free == ("psi",) and t.warnings == []
            assert "    free psi\n" in dsl.write_task(t.build())
        else:
            with pytest.warns(TaskWarning, match="element 'Down' gives 'psi' no constraint"):
                t.build()


def test_explain_lists_an_elements_free_outputs_and_the_states_that_run_it(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """'free: psi' under the element's table and under the state that runs it; an output
    the element leaves out unsaid is 'free, not said to be' at the element only."""
    from snapfit.cli import main

    for body, line in ((_FREE, "  free: psi"), (_LEFT_OUT, "  free, not said to be: psi")):
        path = tmp_path / "d.task"
        path.write_text(_downward(body), encoding="utf-8")
        assert main(["explain", str(path)]) == 0
        out = capsys.readouterr().out
        element = out.split("element Downward", 1)[1].split("\n\n", 1)[0]
        state = out.split("state downward", 1)[1].split("\n\n", 1)[0]
        assert line in element.splitlines()
        assert ("  free: psi" in state.splitlines()) == (body == _FREE)
        assert "not said to be" not in state


@pytest.mark.parametrize("syntax", ["task", "yaml"])
def test_5000_held_names_that_are_no_output_in_an_element_are_eleven_errors(
        syntax: str) -> None:
    """'hold x a0 ... a4999 phi psi' in an element (YAML: 5,000 'aN: hold' constraints)
    was 5,000 errors in words of its own ("element 'Downward': unknown output 'a0'"), and
    5,000 more at the first line of the state that runs it; now those of a state
    (dsl.name_suggestions.unknown_in_list), at the element only: the first ten, then one
    counting the rest."""
    names = [f"a{i}" for i in range(5000)]
    text = DOWNWARD.read_text(encoding="utf-8")
    if syntax == "task":
        text = text.replace("    hold x phi psi\n", f"    hold x {' '.join(names)} phi psi\n")
    else:
        text = dsl.write_yaml(dsl.load_text(text, "t.task", "task"))
        at = text.index("      x: hold\n", text.index("  Downward:\n"))
        text = text[:at] + "".join(f"      {n}: hold\n" for n in names) + text[at:]
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, f"t.{syntax}", syntax)
    diags = e.value.diagnostics
    assert [d.key_path for d in diags] == [f"elements.Downward.constraints.a{i}"
                                           for i in range(11)]
    assert diags[0].message == "unknown output 'a0'; outputs are x, y, z, phi, psi, theta"
    assert diags[-1].message.startswith(
        "4,990 more names in the constraints of element 'Downward' are no output: 'a10', ")
    assert diags[-1].hint == "constraints are on the outputs the task declares"
