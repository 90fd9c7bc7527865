"""dsl.write_yaml: a task back to YAML text that reads back to the same task, in file style."""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from dsl.yaml.writer import NotWritableError

ROOT = Path(__file__).resolve().parents[2]
TASKS = sorted((ROOT / "tasks").glob("*.yaml"))
WARN = sorted((ROOT / "tests" / "bad_tasks").glob("warn_*.yaml"))
MINIMAL = ROOT / "tests" / "dsl" / "data" / "minimal.yaml"

# Forms of the YAML surface the shipped task does not use, each swapped into minimal.yaml.
VARIANTS = {
    "compliant": ("psi: hold", "psi: {compliant: {stiffness: 2 N m/rad, gain: 10 deg/s/(N m)}}"),
    "relative": ("z: {position: 25 mm}", "z: {position: -5 mm, relative: true, gain: 4 /s}"),
    "hold_gain": ("psi: hold", "psi: {hold: true, gain: 3 /s}"),
    "normal": ("z_u: {uniform: [-5 mm, 5 mm]}", "z_u: {normal: [0 mm, 1.5 mm]}"),
    "fixed_dist": ("z_u: {uniform: [-5 mm, 5 mm]}", "z_u: 0.25 mm"),
    "expr_output": ("outputs: [x, y, z, phi, theta, psi]",
                    "outputs: [x, y, z, phi, theta, psi, {xy: x + y}]"),
    "long_transition": ('- "Fz > 4 N -> done"', "- {when: Fz > 4 N, goto: done}"),
    "long_timeout": ("timeout: 3 s -> failed", "timeout: {after: 250 ms, goto: failed}"),
    "params": ("scene:\n  name: estop_box",
               "scene:\n  name: estop_box\n  params: {slot: 2, friction: 0.4}"),
    "home": ("period: 1 ms",
             "period: 1 ms\n  home: [0 deg, -90 deg, 90 deg, -90 deg, -90 deg, 1 rad]"),
}


def _roundtrip(task: dsl.Task) -> dsl.Task:
    return dsl.load_text(dsl.write_yaml(task), "<written>")


@pytest.mark.parametrize("path", [*TASKS, MINIMAL, *WARN], ids=lambda p: p.stem)
def test_written_yaml_reads_back_to_the_same_task(path: Path) -> None:
    """load_text(write_yaml(t)) == t, and the JSON dumps agree, for shipped and test tasks."""
    task, _ = dsl.load_with_warnings(path.read_text(encoding="utf-8"), str(path))
    back, _ = dsl.load_with_warnings(dsl.write_yaml(task), "<written>")
    assert back == task
    assert dsl.to_json(back) == dsl.to_json(task)


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_every_surface_form_round_trips(name: str) -> None:
    """Compliant, relative, hold-with-gain, distributions, expression outputs, long forms."""
    old, new = VARIANTS[name]
    text = MINIMAL.read_text(encoding="utf-8")
    assert old in text
    task = dsl.load_text(text.replace(old, new, 1))
    assert _roundtrip(task) == task


@pytest.mark.parametrize("path", TASKS, ids=lambda p: p.stem)
def test_writing_is_idempotent(path: Path) -> None:
    """Written text, read and written again, is the same text: the output is canonical."""
    once = dsl.write_yaml(dsl.load(path))
    assert dsl.write_yaml(dsl.load_text(once)) == once


def test_written_yaml_uses_the_short_forms_of_the_shipped_file() -> None:
    """Readable units, parameter names, 'hold', {mode: value}, quoted 'COND -> STATE', 'T -> state',
    texts kept."""
    text = dsl.write_yaml(dsl.load(ROOT / "tasks" / "estop_button.yaml"))
    for piece in ("period: 1 ms", "torque: 5 N m", "x: hold",
                  "x: {position: 5.5 mm}", "z: {force: contact_force, gain: contact_gain}",
                  '- "Fz > 5 N -> level_on_top"', "theta: {velocity: -level_speed}",
                  "z: {velocity: -40 mm/s}", "contact_gain: 1 mm/s/N",
                  "timeout: 4 s -> failed", "box_x: {uniform: [-3 mm, 3 mm]}",
                  "- fixed: {rpy: [180 deg, 0 deg, 0 deg]}", "- translate: {z: -z_u}",
                  "uncertain: true", "torque_gain: 20 deg/s/(N m)",
                  "description: Push down with 20 N until the snap."):
        assert piece in text, piece


def test_a_task_no_yaml_file_can_say_is_refused() -> None:
    """robot.model = None (only possible in code) raises NotWritableError, not wrong text."""
    task = dsl.load(MINIMAL)
    robot = task.robot.model_copy(update={"model": None})
    with pytest.raises(NotWritableError, match=r"robot\.model"):
        dsl.write_yaml(task.model_copy(update={"robot": robot}))


def test_a_force_setpoint_that_varies_keeps_its_own_gain() -> None:
    """'force z 3 N + 2 N/s * time_in_state gain contact_gain' was written with the
    setpoint's expression as its gain too, so fmt --to yaml refused its own output."""
    text = (ROOT / "tasks" / "estop_button.task").read_text(encoding="utf-8")
    old = "    force z 8 N gain contact_gain\n"
    assert old in text
    task = dsl.load_text(text.replace(
        old, "    force z 3 N + 2 N/s * time_in_state gain contact_gain\n", 1),
        str(ROOT / "tasks" / "x.task"), "task")
    written = dsl.write_yaml(task)
    assert "{force: 3 N + 2 N/s * time_in_state, gain: contact_gain}" in written
    assert dsl.load_text(written, str(ROOT / "tasks" / "x.yaml"), "yaml").states == task.states
