"""dsl.task_schema: a valid draft 2020-12 schema, generated from the reader's tables."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import jsonschema
import pytest
import yaml

import dsl
from dsl import model as m
from dsl.control_modes import HoldMode
from dsl.fields import Q
from dsl.robot_spec import Limits, RobotSpec
from dsl.scene_spec import SensorSpec
from dsl.units import FORCE
from dsl.yaml.reader import Key
from dsl.yaml.values import quantity_value
from dsl.yaml.writer import SECTIONS
from snapfit.cli import main

ROOT = Path(__file__).resolve().parents[2]
TASKS = sorted((ROOT / "tasks").glob("*.yaml"))
MINIMAL = (ROOT / "tests" / "dsl" / "data" / "minimal.yaml").read_text(encoding="utf-8")


def _validator() -> jsonschema.Draft202012Validator:
    schema = dsl.task_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def _errors(text: str) -> list[str]:
    return [e.message for e in _validator().iter_errors(yaml.safe_load(text))]


def _state_schema(schema: dict[str, Any]) -> dict[str, Any]:
    states: dict[str, Any] = schema["properties"]["states"]["additionalProperties"]
    return states


def test_schema_is_a_valid_draft_2020_12_schema() -> None:
    """The schema passes the 2020-12 meta-schema and names its dialect."""
    schema = dsl.task_schema()
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    jsonschema.Draft202012Validator.check_schema(schema)


@pytest.mark.parametrize("path", TASKS, ids=lambda p: p.stem)
def test_every_shipped_task_validates(path: Path) -> None:
    """Each tasks/*.yaml is valid against the schema."""
    assert _errors(path.read_text(encoding="utf-8")) == []


BAD_EDITS = {
    "unknown key": ("filter: 10 ms", "filter_windwo: 10 ms"),
    "unknown section": ("states:", "stats:"),
    "wrong mode name": ("z: {velocity: -8 mm/s}", "z: {speed: -8 mm/s}"),
    "two modes": ("z: {position: 25 mm}", "z: {position: 25 mm, velocity: 1 mm/s}"),
    "key of another mode": ("z: {velocity: -8 mm/s}", "z: {velocity: -8 mm/s, gain: 8 /s}"),
    "wrong final kind": ("done: success", "done: succes"),
    "unknown transform": ("- rotate_zyx: [phi, theta, psi]", "- rotate_xyz: [phi, theta, psi]"),
    "quantity without unit": ("period: 1 ms", "period: '1'"),
    "unknown unit": ("z: {position: 25 mm}", "z: {position: 25 mmm}"),
    "transition without target": ('"Fz > 4 N -> done"', '"Fz > 4 N"'),
    "missing required key": ("  flange: flange\n", ""),
}


@pytest.mark.parametrize("name", sorted(BAD_EDITS))
def test_bad_files_fail_validation(name: str) -> None:
    """A task with one typical mistake does not validate."""
    old, new = BAD_EDITS[name]
    assert old in MINIMAL
    assert _errors(MINIMAL.replace(old, new, 1)) != []


def test_the_minimal_task_and_its_long_forms_validate() -> None:
    """The base task, and it with {when, goto}, {after, goto}, compliant and normal, pass."""
    text = (MINIMAL.replace('- "Fz > 4 N -> done"', "- {when: Fz > 4 N, goto: done}")
            .replace("timeout: 3 s -> failed", "timeout: {after: 3 s, goto: failed}")
            .replace("psi: hold", "psi: {compliant: {stiffness: 2 N m/rad}}")
            .replace("{uniform: [-5 mm, 5 mm]}", "{normal: [0 mm, 1 mm]}"))
    assert _errors(MINIMAL) == []
    assert _errors(text) == []


def test_sections_mirror_the_key_tables() -> None:
    """Each section's properties are exactly its key table's keys; required ones required."""
    schema = dsl.task_schema()
    robot = schema["properties"]["robot"]
    table = SECTIONS[RobotSpec]
    assert list(robot["properties"]) == list(table)
    assert robot["required"] == [k for k, spec in table.items() if spec.required]
    assert list(_state_schema(schema)["properties"]) == list(SECTIONS[m.State])
    assert list(schema["properties"]) == list(SECTIONS[m.Task])


def test_constraint_modes_come_from_the_model() -> None:
    """Every mode of the Constraint union is an alternative of a constraint, plus 'hold'."""
    constraint = _state_schema(dsl.task_schema())["properties"]["constraints"]
    alternatives = constraint["additionalProperties"]["oneOf"]
    modes = {a["required"][0] for a in alternatives if "required" in a}
    assert modes == {"position", "hold", "velocity", "force", "compliant", "spiral", "wiggle"}
    assert {"const": "hold", "description": HoldMode.__doc__} in alternatives


def test_a_new_key_in_a_table_appears_in_the_schema(monkeypatch: pytest.MonkeyPatch) -> None:
    """The schema is generated: a key added to the sensor table shows up, with its unit."""
    q = Q(FORCE, "force_noise_max", "a force noise")
    monkeypatch.setitem(SECTIONS[SensorSpec], "force_noise_max",  # type: ignore[index]
                        Key("noise_force_n", quantity_value(q), False))
    sensor = dsl.task_schema()["properties"]["scene"]["properties"]["sensor"]
    assert "force_noise_max" in sensor["properties"]
    assert "a force [N]" in sensor["properties"]["force_noise_max"]["description"]


def test_the_sensor_force_range_is_in_the_schema_from_its_model_field_alone() -> None:
    """force_range was added as one model field: the schema has it, optional, with its unit."""
    sensor = dsl.task_schema()["properties"]["scene"]["properties"]["sensor"]
    assert "force_range" in sensor["properties"] and "force_range" not in sensor["required"]
    assert "above 0 N and at most 10000 N" in sensor["properties"]["force_range"]["description"]


@pytest.mark.parametrize(("value", "valid"), [
    ("60 N", True), ("0.06 kN", True), ("60 kg", False), ("60 N m", False), ("60", False)])
def test_a_quantity_in_the_wrong_unit_fails_validation(value: str, valid: bool) -> None:
    """Each quantity's allowed units are a pattern: an editor flags 'force: 60 kg'."""
    assert "{force: 60 N," in MINIMAL
    text = MINIMAL.replace("{force: 60 N,", f"{{force: {value},", 1)
    assert (_errors(text) == []) is valid


@pytest.mark.parametrize(("key", "value"), [
    ("position_gain", "8 1/s"), ("position_gain", "8 /s"), ("position_gain", "8 Hz"),
    ("force_gain", "0.5 mm/s/N"), ("force_gain", "0.5 mm/(N s)"),
    ("torque_gain", "20 deg/s/(N m)"), ("torque_gain", "20 deg/s/Nm")])
def test_the_usual_spellings_of_compound_units_validate(key: str, value: str) -> None:
    """The unit patterns take the spellings the docs and the writer use."""
    schema = dsl.task_schema()
    field = schema["properties"]["defaults"]["properties"][key]
    validator = jsonschema.Draft202012Validator({"$defs": schema["$defs"], **field})
    assert list(validator.iter_errors(value)) == []


def test_descriptions_come_from_the_model_docstrings() -> None:
    """Sections and forms carry the first paragraph of their model class's docstring."""
    schema = dsl.task_schema()
    assert _state_schema(schema)["description"].startswith("One state of the machine")
    limits = schema["properties"]["robot"]["properties"]["limits"]
    assert " ".join(limits["description"].split()) == " ".join((Limits.__doc__ or "").split())
    assert "a torque [N m]" in limits["properties"]["torque"]["description"]


def test_schema_command_prints_the_schema(capsys: pytest.CaptureFixture[str]) -> None:
    """assembly-run schema prints exactly dsl.task_schema() as JSON."""
    assert main(["schema"]) == 0
    assert json.loads(capsys.readouterr().out) == dsl.task_schema()


@pytest.mark.parametrize(("value", "valid"), [
    ("max_force", True), ("2 * max_force", True), ("max_force + 5 N", True),
    ("-max_force", True), ("60 kg", False)])
def test_a_parameter_expression_is_a_quantity_to_the_schema(value: str, valid: bool) -> None:
    """A quantity may be an expression of parameters (its unit is checked on load); a
    plain quantity in a wrong unit is still flagged."""
    text = MINIMAL.replace("{force: 60 N,", f"{{force: {value},", 1)
    text = text.replace("\nrobot:", "\nparams: {max_force: 60 N}\nrobot:", 1)
    assert "params:" in text
    assert (_errors(text) == []) is valid


def test_the_params_section_takes_names_and_quantities() -> None:
    base = MINIMAL.replace("\nrobot:", "\nparams: {PLACE}\nrobot:", 1)
    assert _errors(base.replace("PLACE", "push: 25 N, speed: 2 * push")) == []
    assert _errors(base.replace("PLACE", "'not a name': 25 N")) != []
