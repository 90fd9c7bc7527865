"""Mistakes a first user of the builder made, each refused as plainly as in a task file:
the scene's checks in build(), a boolean for a number, a near keyword, pydantic's wording
kept out of the messages, one message for one mistake."""

from __future__ import annotations

import pytest

from dsl.errors import TaskFileError
from snapfit.api import TaskBuilder, estop_box, ft_sensor, mm, ms, normal, uniform, ur5e
from tests.api.helpers import holding, next_line, shipped, small_task


def test_build_runs_the_scene_checks_at_the_scene_call() -> None:
    """A scene parameter the scene lacks is refused by build(), as check refuses it in a
    file, at the line of the estop_box() call (not only later by run())."""
    y = shipped()
    line = next_line()
    scene = estop_box(sensor=y.scene.sensor, slott=3)
    t, outs = small_task(scene=scene)
    t.initial(holding(t, "hold", outs))
    with pytest.raises(TaskFileError) as info:
        t.build()
    (d,) = info.value.diagnostics
    assert "scene 'estop_box' has no parameter 'slott' (did you mean 'slot'?)" in d.message
    assert d.pos is not None and d.pos.line == line


def test_a_boolean_scene_parameter_is_refused_not_taken_as_1() -> None:
    with pytest.raises(TypeError, match=r"estop_box\(\) takes slot= as a number, a quantity, "
                                        r"a name or a distribution, got True"):
        estop_box(sensor=ft_sensor(filter=10 * ms), slot=True)


def test_a_near_keyword_for_a_required_one_gets_a_did_you_mean() -> None:
    lim = shipped().robot.limits
    with pytest.raises(TypeError, match=r"ur5e\(\) is missing the keyword argument limits "
                                        r"\(got 'limit': did you mean 'limits'\?\)"):
        ur5e(limit=lim, period=1 * ms)  # type: ignore[arg-type]
    assert ur5e(limits=lim, period=1 * ms).limits == lim


@pytest.mark.parametrize(("make", "text"), [
    (lambda: uniform(3 * mm, -3 * mm), "uniform(): uniform(lo, hi) needs lo <= hi"),
    (lambda: normal(0 * mm, -1 * mm), "normal(): normal(mean, std) needs std >= 0"),
])
def test_a_model_check_reads_without_pydantic_wording(make: object, text: str) -> None:
    """No empty location (': :') and no 'Value error,' lead in the message."""
    with pytest.raises(TaskFileError) as info:
        make()  # type: ignore[operator]
    (d,) = info.value.diagnostics
    assert d.message == text


def test_no_initial_state_is_said_once() -> None:
    """An empty builder: 'no initial state' and not also "unknown state ''"."""
    y = shipped()
    t = TaskBuilder("empty", robot=y.robot, scene=y.scene, gains=y.defaults)
    with pytest.raises(TaskFileError) as info:
        t.build()
    messages = [d.message for d in info.value.diagnostics]
    assert any(m.startswith("no initial state") for m in messages)
    assert not any("unknown state ''" in m for m in messages)


@pytest.mark.parametrize(("change", "text"), [
    ({"robot": "ur5e"}, "TaskBuilder: robot= is the task's robot section, made with "
                        "ur5e(limits=limits(...), ...), or a loaded task's .robot; got the str "
                        "'ur5e'"),
    ({"scene": "estop_box"}, "TaskBuilder: scene= is the task's scene section, made with "
                             "estop_box(sensor=ft_sensor(...), ...)"),
    ({"gains": {"position_gain": 8}}, "TaskBuilder: gains= is the task's gains section, made "
                                      "with gains(position_gain=..., ...)"),
    ({"gains": None}, "got the NoneType None"),
    ({"name": 5}, "TaskBuilder: the task's name is a text such as 'estop_button', got the "
                  "int 5"),
    ({"description": ["a", "list"]}, "TaskBuilder: description is a text, got the list"),
])
def test_a_section_given_by_its_name_or_a_wrong_type_is_refused_at_the_call(
        change: dict[str, object], text: str) -> None:
    """A robot given as its name crashed with AttributeError ('str' object has no
    attribute 'pos') inside the builder, and a number for the task's name passed until
    build() raised pydantic's own error: each is a TypeError at the call that names the
    argument and what makes a right one."""
    y = shipped()
    args: dict[str, object] = {"name": "t", "description": "", "robot": y.robot,
                               "scene": y.scene, "gains": y.defaults, **change}
    name, description = args.pop("name"), args.pop("description")
    with pytest.raises(TypeError) as info:
        TaskBuilder(name, description, **args)  # type: ignore[arg-type]
    assert text in str(info.value)
