"""Parameters (dsl.params): folded to SI values at load time, names kept and written back,
the same in both syntaxes, the builder and a run's --param override."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import dsl
from dsl import model as m
from dsl.control_modes import PositionMode, VelocityMode
from dsl.errors import TaskFileError, TaskWarning
from dsl.expression_tree import BinOp, Compare, Num
from dsl.params import OverrideFormError, ParamError, parse_overrides

ROOT = Path(__file__).resolve().parents[2]

BASE_TASK = (ROOT / "tests" / "bad_tasks" / "warn_param_unused_task.task").read_text()
BASE_YAML = (ROOT / "tests" / "bad_tasks" / "warn_param_unused.yaml").read_text()

# A task using parameters everywhere a quantity stands: a limit, setpoints, a gain, a
# threshold in a condition, arithmetic, a timeout.
PARAMS_TASK = (BASE_TASK
               .replace("param contact = 4 N\nparam spare = 2 mm\n",
                        "param contact = 4 N\nparam speed = 8 mm/s\nparam above = 20 mm\n"
                        "param press = contact + 1 N\nparam wait = 3 s\n")
               .replace("limits force 60 N", "limits force 15 * press")
               .replace("move z to 25 mm", "move z to above + 5 mm")
               .replace("move z at -8 mm/s", "move z at -speed")
               .replace("until Fz > contact", "until Fz > 2 * press - contact")
               .replace("timeout 3 s -> failed", "timeout wait -> failed"))
PARAMS_YAML = (BASE_YAML
               .replace("params: {contact: 4 N, spare: 2 mm}",
                        "params: {contact: 4 N, speed: 8 mm/s, above: 20 mm, "
                        "press: contact + 1 N, wait: 3 s}")
               .replace("force: 60 N", "force: 15 * press")
               .replace("z: {position: 25 mm}", "z: {position: above + 5 mm}")
               .replace("z: {velocity: -8 mm/s}", "z: {velocity: -speed}")
               .replace('"Fz > contact -> done"', '"Fz > 2 * press - contact -> done"')
               .replace("timeout: 3 s -> failed", "timeout: wait -> failed"))


def _task() -> m.Task:
    return dsl.load_text(PARAMS_TASK, "p.task", "task")


def test_the_two_syntaxes_give_one_model_with_the_names() -> None:
    """The same parameterised task in .task and YAML: equal JSON, names included."""
    a, b = _task(), dsl.load_text(PARAMS_YAML, "p.yaml")
    assert dsl.to_json(a) == dsl.to_json(b)
    assert a.params["press"].text == "contact + 1 N"
    assert dsl.check(a) == []


def test_values_are_folded_to_si_floats() -> None:
    """The runtime reads plain SI floats; the expression text sits in param_exprs."""
    t = _task()
    assert t.params["press"].value_si == 5.0
    assert t.robot.limits.max_force_n == 75.0
    assert t.robot.limits.src("max_force_n") == "15 * press"
    search = t.states["search"]
    velocity = search.constraints["z"]
    assert isinstance(velocity, VelocityMode)
    assert type(velocity.velocity_si) is float and velocity.velocity_si == -0.008
    assert velocity.src("velocity_si") == "-speed"
    approach = t.states["approach"].constraints["z"]
    assert isinstance(approach, PositionMode)
    assert math.isclose(approach.setpoint_si, 0.025) and approach.src("setpoint_si") == \
        "above + 5 mm"
    assert search.timeout is not None and search.timeout.after_s == 3.0
    assert search.timeout.src("after_s") == "wait"


def test_a_condition_folds_its_constant_part_and_keeps_its_text() -> None:
    """``Fz > 2 * press - contact`` compares Fz with one Num of 6 N whose text is the
    expression: the runtime sees a number, the writers see the names."""
    cond = _task().states["search"].transitions[0].condition
    assert isinstance(cond, Compare) and isinstance(cond.right, Num)
    assert cond.right.value_si == 6.0 and cond.right.source == "2 * press - contact"
    assert cond.to_text() == "Fz > 2 * press - contact"


def test_a_folded_sum_inside_arithmetic_keeps_its_brackets() -> None:
    text = PARAMS_TASK.replace("until Fz > 2 * press - contact",
                               "until Fz - (press + contact) > 0 N")
    cond = dsl.load_text(text, "p.task", "task").states["search"].transitions[0].condition
    assert isinstance(cond, Compare) and isinstance(cond.left, BinOp)
    assert cond.to_text() == "Fz - (press + contact) > 0 N"
    assert isinstance(cond.left.right, Num) and cond.left.right.value_si == 9.0


@pytest.mark.parametrize("syntax", ["task", "yaml"])
def test_both_writers_write_the_names_back(syntax: str) -> None:
    """fmt either way keeps every parameter and every use of one by name."""
    task = _task()
    text = dsl.write_task(task) if syntax == "task" else dsl.write_yaml(task)
    for piece in ("contact + 1 N", "15 * press", "above + 5 mm", "-speed",
                  "Fz > 2 * press - contact", "wait -> failed"):
        assert piece in text, piece
    assert dsl.load_text(text, "w", syntax) == task


def test_a_parameter_is_used_after_its_declaration_only() -> None:
    """Parameters are constants defined before use, so there are no cycles."""
    text = PARAMS_TASK.replace("param contact = 4 N\n", "").replace(
        "param wait = 3 s\n", "param wait = 3 s\nparam contact = 4 N\n")
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, "p.task", "task")
    assert "parameter 'contact' is used before it is declared, at line " in \
        e.value.first.message


def test_a_parameter_declared_twice_is_an_error() -> None:
    text = PARAMS_TASK.replace("param wait = 3 s\n", "param wait = 3 s\nparam wait = 4 s\n")
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, "p.task", "task")
    assert e.value.first.message == "parameter 'wait' is declared twice (first at line 7)"


def test_a_folded_value_is_still_range_checked() -> None:
    """A parameter cannot smuggle a value past a field's range: 15 * press is a limit."""
    text = PARAMS_TASK.replace("15 * press", "300 * press")
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, "p.task", "task")
    assert "is out of range; a force limit is above 0 N and at most 1000 N" in e.value.first.message


@pytest.mark.parametrize("syntax", ["task", "yaml"])
def test_an_override_replaces_the_value_and_everything_derived(syntax: str) -> None:
    text = PARAMS_TASK if syntax == "task" else PARAMS_YAML
    t = dsl.load_with_warnings(text, "p", syntax, params={"contact": "2 N"})[0]
    assert t.params["contact"].value_si == 2.0 and t.params["press"].value_si == 3.0
    assert t.robot.limits.max_force_n == 45.0


@pytest.mark.parametrize(("given", "message"), [
    ({"contakt": "2 N"}, "--param contakt=...: unknown parameter 'contakt' (did you mean "
                         "'contact'?); parameters are contact, speed, above, press, wait"),
    ({"contact": "2 mm"}, "--param contact=2 mm: 'contact' is a force [N], got a length [mm]"),
])
def test_a_bad_override_is_a_param_error(given: dict[str, str], message: str) -> None:
    with pytest.raises(ParamError) as e:
        dsl.load_with_warnings(PARAMS_TASK, "p", "task", params=given)
    assert e.value.first.message == message


@pytest.mark.parametrize(("given", "fields"), [
    ({"contakt": "2 N"}, ("contakt", None, "unknown parameter 'contakt' (did you mean "
                          "'contact'?); parameters are contact, speed, above, press, wait", "")),
    ({"contact": "2 mm"}, ("contact", "2 mm", "'contact' is a force [N], got a length [mm]",
                           "")),
    ({"contact": "2 q"}, ("contact", "2 q", "unknown unit 'q'; units are m, cm, mm, um, kg, g, "
                          "s, ms, rad, deg, N, mN, kN, Nm, Nmm, Hz, and their products and "
                          "quotients (N m, mm/s, mm/s^2)", "4 N")),
    ({"wait": "1e400 s"}, ("wait", "1e400 s", "1e400 s is out of range; a parameter value is "
                           "a finite number", "")),
])
def test_a_param_error_carries_the_name_the_value_and_the_reason(
        given: dict[str, str], fields: tuple[str, str | None, str, str]) -> None:
    """A caller words the override's place from the fields (a sweep's manifest key
    params.NAME), never from the --param message, which is made from them."""
    with pytest.raises(ParamError) as e:
        dsl.load_with_warnings(PARAMS_TASK, "p", "task", params=given)
    err = e.value
    assert (err.name, err.given, err.reason, err.example) == fields
    shown = "..." if err.given is None else err.given
    assert err.option_words() == f"--param {err.name}={shown}: {err.reason}"
    assert [d.message for d in err.diagnostics] == [err.option_words()]
    assert err.first.hint == ("a --param value is a quantity, e.g. --param 'contact=4 N'"
                              if err.example else "")


def test_a_text_that_is_no_pair_is_an_override_form_error() -> None:
    with pytest.raises(OverrideFormError) as e:
        parse_overrides(["contact_force"])
    assert e.value.first.message == ("--param takes NAME=VALUE, e.g. --param push_force=30 N; "
                                     "got 'contact_force'")
    assert (e.value.name, e.value.given) == ("contact_force", None)


def test_overrides_are_read_as_name_equals_value() -> None:
    assert parse_overrides(["a=3 N", " b = 2 mm/s"]) == {"a": "3 N", "b": "2 mm/s"}
    with pytest.raises(ParamError):
        parse_overrides(["3 N"])


def test_the_builder_keeps_parameter_names() -> None:
    """t.param returns a quantity usable in arithmetic whose model value keeps the name."""
    from snapfit.api import N, TaskBuilder, mm, mm_s
    shipped = dsl.load(ROOT / "tasks" / "estop_button.yaml")
    t = TaskBuilder("p", robot=shipped.robot, scene=shipped.scene, gains=shipped.defaults)
    push = t.param("push", 25 * N)
    speed = t.param("speed", 12 * mm_s)
    assert str(push + 5 * N) == "push + 5 N" and (push + 5 * N).value_si == 30.0
    assert str(2 * speed) == "2 * speed" and math.isclose((2 * speed).value_si, 0.024)
    assert str(-speed) == "-speed"
    assert t._params["push"].text == "25 N"
    assert str(speed + 1 * mm_s) == "speed + 1 mm/s"
    assert not hasattr(mm, "expr")  # units stay units


def test_the_builder_warns_of_an_unused_parameter_and_refuses_a_shadowing_one() -> None:
    """The checks of parameters are the model's, so the builder gives the files' messages."""
    from snapfit.api import N, TaskBuilder, s
    from tests.api.helpers import holding, small_task

    def task(names: tuple[str, ...]) -> TaskBuilder:
        t, outs = small_task()
        for name in names:
            t.param(name, 2 * N)
        state = holding(t, "s", outs)
        state.timeout(5 * s, "failed")
        t.initial(state)
        return t

    t = task(("spare",))
    with pytest.warns(TaskWarning, match="parameter 'spare' is never used"):
        t.build()
    assert [d.message for d in t.warnings] == ["parameter 'spare' is never used"]
    with pytest.raises(TaskFileError) as e:
        task(("z",)).build()
    assert [d.message for d in e.value.diagnostics] == [
        "parameter 'z' has the name of an output of this task; a condition could not tell "
        "them apart"]


@pytest.mark.parametrize("syntax", ["task", "yaml"])
def test_an_infinite_parameter_is_a_positioned_error(syntax: str) -> None:
    """1e400 reads as infinity: refused at the parameter, in the file and as an override."""
    text = PARAMS_TASK if syntax == "task" else PARAMS_YAML
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text.replace("3 s", "1e400 s", 1), "p", syntax)
    assert e.value.first.message == "1e400 s is out of range; a parameter value is a finite number"
    assert e.value.first.pos is not None and len(e.value.diagnostics) == 1
    with pytest.raises(ParamError) as o:
        dsl.load_with_warnings(text, "p", syntax, params={"wait": "1e400 s"})
    assert o.value.first.message == ("--param wait=1e400 s: 1e400 s is out of range; a "
                                     "parameter value is a finite number")


def test_a_parameter_used_above_its_declaration_is_told_where_it_is() -> None:
    """'param press = contact_force + 1 N' above contact_force's line said 'the task
    declares no parameters', though it declares five."""
    from pathlib import Path

    import dsl
    from dsl.errors import TaskFileError

    path = Path(__file__).resolve().parents[2] / "tasks" / "estop_button.task"
    text = path.read_text(encoding="utf-8")
    at = text.index("\nparam contact_force") + 1
    line = text[:at].count("\n") + 2  # the declaration, one line down after the insert
    bad = text[:at] + "param press = contact_force + 1 N\n" + text[at:]
    try:
        dsl.load_text(bad, str(path), "task")
    except TaskFileError as e:
        messages = [d.message for d in e.diagnostics]
    else:
        raise AssertionError("accepted")
    assert (f"parameter 'contact_force' is used before it is declared, at line {line}: "
            "declare it above the first line that uses it") in messages[0], messages
