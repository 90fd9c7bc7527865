"""dsl.fields: one table of quantity fields on the model, read by every front end and writer.

The sensor's ``force_range`` / ``torque_range`` were added as two model fields and one
grammar alternative each, nothing else: these tests prove that both syntaxes read them,
both writers write them back, the builder takes them, and the range applies everywhere.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from pydantic import ValidationError

import dsl
from dsl import chains, control_modes, robot_spec, scene_spec
from dsl import model as m
from dsl.errors import TaskFileError
from dsl.fields import PHYSICS_STEP_S, Q, keyed, q_of, quantity_fields
from dsl.node import Node
from dsl.robot_spec import Limits, RobotSpec
from dsl.scene_spec import SensorSpec
from dsl.text.writer import write_task
from dsl.units import FORCE, TIME
from dsl.yaml.writer import write_yaml

ROOT = Path(__file__).resolve().parents[2]
MINIMAL = (ROOT / "tests" / "dsl" / "data" / "minimal.yaml").read_text(encoding="utf-8")
MINIMAL_TASK = write_task(dsl.load_text(MINIMAL, "minimal.yaml"))


def _yaml(sensor: str) -> str:
    return MINIMAL.replace("sensor: {filter: 10 ms}", f"sensor: {{{sensor}}}")


def _task(sensor: str) -> str:
    assert "    sensor filter 10 ms\n" in MINIMAL_TASK
    return MINIMAL_TASK.replace("    sensor filter 10 ms\n", f"    sensor {sensor}\n")


def test_the_force_range_reads_the_same_in_both_syntaxes() -> None:
    """force_range / torque_range: same key, same units, same SI value, YAML and .task."""
    y = dsl.load_text(_yaml("filter: 10 ms, force_range: 200 N, torque_range: 8 N m"), "a.yaml")
    t = dsl.load_text(_task("filter 10 ms, force_range 200 N, torque_range 8 N m"), "a.task",
                      syntax="task")
    assert y.scene.sensor.force_range_n == 200.0 and y.scene.sensor.torque_range_nm == 8.0
    assert dsl.to_json(y) == dsl.to_json(t)


def test_the_force_range_is_optional_and_written_only_when_given() -> None:
    """Without it nothing changes; with it, both writers write it and read it back."""
    plain = dsl.load_text(MINIMAL, "a.yaml")
    assert plain.scene.sensor.force_range_n is None
    assert "force_range" not in write_yaml(plain) and "force_range" not in write_task(plain)
    given = dsl.load_text(_yaml("filter: 10 ms, force_range: 200 N"), "a.yaml")
    assert "force_range: 200 N" in write_yaml(given)
    assert "force_range 200 N" in write_task(given)
    assert dsl.load_text(write_yaml(given), "b.yaml") == given
    assert dsl.load_text(write_task(given), "b.task", syntax="task") == given


def test_the_builder_takes_the_force_range_by_the_same_name() -> None:
    """ft_sensor(force_range=...) fills the same field, with the same dimension check."""
    from snapfit.api import N, Nm, ft_sensor, ms

    sensor = ft_sensor(filter=10 * ms, force_range=200 * N)
    assert sensor.force_range_n == 200.0
    with pytest.raises(TaskFileError, match=r"a force range must be a force \[N\]"):
        ft_sensor(filter=10 * ms, force_range=200 * Nm)


@pytest.mark.parametrize(("yaml_value", "task_value", "message"), [
    ("force_range: -1 N", "force_range -1 N",
     "-1 N is out of range; a force range is above 0 N and at most 10000 N"),
    ("force_range: 200 kg", "force_range 200 kg",
     "a force range must be a force [N], got a mass [kg] ('kg')"),
    ("force_range: .nan N", "force_range 1e999 N", "is out of range; a force range is"),
])
def test_one_message_for_a_bad_force_range_in_both_syntaxes(
        yaml_value: str, task_value: str, message: str) -> None:
    """The range and dimension of the field give the message, the same in both syntaxes."""
    for text, syntax in ((_yaml(f"filter: 10 ms, {yaml_value}"), "yaml"),
                         (_task(f"filter 10 ms, {task_value}"), "task")):
        with pytest.raises(TaskFileError) as e:
            dsl.load_text(text, f"a.{syntax}", syntax=syntax)  # type: ignore[arg-type]
        if "nan" in yaml_value and syntax == "yaml":
            continue  # '.nan N' is not a number YAML's quantity reader knows
        assert message in e.value.first.message
        assert e.value.first.key_path == "scene.sensor.force_range"


def test_the_front_end_tables_are_the_model_fields() -> None:
    """The YAML key tables of limits, sensor and defaults list exactly the fields' keys
    (besides the sensor's ``preset``, a name, not a quantity)."""
    from dsl.yaml.writer import SECTIONS

    for model in (Limits, SensorSpec, m.Defaults):
        table = {k: v for k, v in SECTIONS[model].items() if k != "preset"}
        assert list(table) == list(keyed(model))
        assert [k.field for k in table.values()] == [f for f, _ in keyed(model).values()]


def test_every_float_field_of_the_model_declares_a_quantity() -> None:
    """No quantity field without its Q: the schema and writers would not know its unit."""
    modules = (m, chains, control_modes, robot_spec, scene_spec)  # the model's modules
    nodes = [c for mod in modules for c in vars(mod).values()
             if isinstance(c, type) and issubclass(c, Node) and c is not Node]
    assert control_modes.PositionMode in nodes and chains.Fixed in nodes
    for cls in nodes:
        declared = dict(quantity_fields(cls))
        for name, info in cls.model_fields.items():
            # Scene parameters (a dict of plain values) are the scene's, not quantities.
            if "float" in str(info.annotation) and "dict" not in str(info.annotation):
                assert name in declared, f"{cls.__name__}.{name} has no dsl.fields.Q"


def test_the_model_refuses_out_of_range_values_however_it_is_built() -> None:
    """A snapshot or model_validate cannot hold an infinite limit or a zero period either."""
    with pytest.raises(ValidationError, match="a force limit is above 0 N and at most 1000 N"):
        Limits(max_force_n=math.inf, max_torque_nm=5.0, max_joint_speed_rad_s=1.0)
    with pytest.raises(ValidationError, match="not a whole number of physics steps"):
        q = q_of(RobotSpec, "control_period_s")
        RobotSpec(joints=("a",), flange="f", ft_sensor="s", control_period_s=0.0015,
                  limits=Limits(max_force_n=60.0, max_torque_nm=5.0,
                                max_joint_speed_rad_s=1.0))
    assert q.step == PHYSICS_STEP_S


@pytest.mark.parametrize(("value", "ok"), [
    (0.001, True), (0.002, True), (0.1, True), (0.0015, False), (0.0, False), (0.2, False),
    (math.inf, False), (math.nan, False), (1e-12, False)])
def test_the_control_period_range(value: float, ok: bool) -> None:
    """1 ms to 100 ms, a whole number of the 1 ms physics step, finite."""
    assert (q_of(RobotSpec, "control_period_s").problem(value, "x") is None) is ok


def test_range_words() -> None:
    """The range in words, as the messages give it."""
    assert Q(FORCE, "f", "a force", above=0, upto=10).range_words() == "above 0 N and at most 10 N"
    assert Q(TIME, "t", "a time", least=0).range_words() == "at least 0 s"
    assert Q(None, "g", "a gain", above=0).range_words() == "positive"
    assert Q(None, "v", "a velocity").range_words() == "a finite number"


@pytest.mark.parametrize(("yaml_gain", "task_gain"), [
    ("8 1/s", "8 1/s"), ("8 /s", "8 /s"), ("8 Hz", "8 Hz")])
def test_rate_spellings_read_alike_in_both_syntaxes(yaml_gain: str, task_gain: str) -> None:
    """'8 1/s' (once YAML only) and '8 /s' mean one position gain in both syntaxes."""
    y = dsl.load_text(MINIMAL.replace("position_gain: 8 /s", f"position_gain: {yaml_gain}"),
                      "a.yaml")
    t = dsl.load_text(MINIMAL_TASK.replace("position_gain 8 /s", f"position_gain {task_gain}"),
                      "a.task", syntax="task")
    assert y.defaults.position_gain_per_s == t.defaults.position_gain_per_s == 8.0


def test_a_blank_joins_the_same_unit_symbols_in_both_syntaxes() -> None:
    """The grammar's list of symbols that may follow a blank is dsl.units.UNITS itself."""
    import re

    from dsl.units import UNITS

    grammar = (ROOT / "dsl" / "expressions.lark").read_text(encoding="utf-8")
    listed = re.search(r"\(\?=\(([^)]*)\)\\b\)", grammar)
    assert listed is not None and set(listed.group(1).split("|")) == set(UNITS)
    y = dsl.load_text(MINIMAL.replace("torque: 5 N m", "torque: 5000 N mm"), "a.yaml")
    t = dsl.load_text(MINIMAL_TASK.replace("torque 5 N m", "torque 5000 N mm"), "a.task",
                      syntax="task")
    assert y.robot.limits.max_torque_nm == t.robot.limits.max_torque_nm == 5.0


@pytest.mark.parametrize("syntax", ["yaml", "task"])
def test_a_non_finite_number_in_a_condition_is_refused_at_it(syntax: str) -> None:
    """'z < 1e999 mm' would be a condition that always holds: refused, in both syntaxes."""
    text = MINIMAL if syntax == "yaml" else MINIMAL_TASK
    assert "Fz > 4 N" in text
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text.replace("Fz > 4 N", "Fz > 1e999 N"), f"a.{syntax}",
                      syntax=syntax)  # type: ignore[arg-type]
    assert e.value.first.message == "1e999 N is out of range; a quantity is a finite number"
    assert e.value.first.pos is not None and e.value.first.pos.col > 1


def test_every_keyed_quantity_is_in_the_language_reference() -> None:
    """docs/language.md has a row for each key (the one place a new key is documented by
    hand, step 3 of docs/architecture.md 'Adding a keyed quantity')."""
    reference = (ROOT / "docs" / "language.md").read_text(encoding="utf-8")
    for model, prefix in ((RobotSpec, ""), (Limits, "limits."), (SensorSpec, "sensor."),
                          (m.Defaults, "")):
        for key in keyed(model):
            assert f"| `{prefix}{key}`" in reference or f"`{key}`" in reference, key
