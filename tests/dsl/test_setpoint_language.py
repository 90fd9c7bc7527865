"""Setpoints that change and search patterns, as both syntaxes write them.

``move z by 1 mm/s * time_in_state`` keeps its expression (the runtime reads it every
tick); ``spiral x y pitch ...`` and ``wiggle psi amplitude ...`` build their modes; the
YAML spelling builds the same model; each syntax writes them back to the same model.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import dsl
from dsl import model as m
from dsl.control_modes import ForceMode, PositionMode, SpiralMode, WiggleMode
from dsl.errors import TaskFileError
from dsl.text.writer import write_task
from dsl.yaml.writer import write_yaml

ROOT = Path(__file__).resolve().parents[2]
BASE = (ROOT / "tests" / "bad_tasks" / "spiral_on_angle_task.task").read_text(encoding="utf-8")
HEAD = BASE.split("state approach:")[0]

STATES = """state approach:
    spiral x y pitch 1.5 mm speed 10 mm/s radius 5 mm gain 12 /s
    move z by -2 mm/s * time_in_state
    wiggle psi amplitude 2 deg frequency 3 Hz
    force theta 0.1 N m + 0.01 N m/s * time_in_state
    until time_in_state > 1 s -> done
    timeout 4 s -> failed
"""


def _task() -> m.Task:
    return dsl.load_text(HEAD + STATES, "t.task", "task")


def test_the_task_syntax_builds_the_patterns_and_keeps_the_expressions() -> None:
    """The spiral on x (with y), the wiggle on psi, and two setpoints read every tick."""
    c = _task().states["approach"].constraints
    assert isinstance(c["x"], SpiralMode)
    assert (c["x"].partner, c["x"].pitch_m, c["x"].speed_m_s, c["x"].radius_m,
            c["x"].gain_per_s) == ("y", 0.0015, 0.01, 0.005, 12.0)
    assert "y" not in c  # the spiral's, not free and not constrained twice
    assert isinstance(c["psi"], WiggleMode) and c["psi"].frequency_hz == 3.0
    assert c["psi"].amplitude_si == pytest.approx(0.0349065850398866)
    assert isinstance(c["z"], PositionMode) and c["z"].relative
    assert c["z"].expr is not None and c["z"].expr.to_text() == "-2 mm/s * time_in_state"
    assert isinstance(c["theta"], ForceMode) and c["theta"].expr is not None


def test_yaml_and_task_write_and_read_back_the_same_model() -> None:
    """task -> YAML -> model and task -> .task -> model: equal JSON."""
    task = _task()
    back_yaml = dsl.load_text(write_yaml(task), "t.yaml", "yaml")
    back_task = dsl.load_text(write_task(task), "t.task", "task")
    assert dsl.to_json(back_yaml) == dsl.to_json(task) == dsl.to_json(back_task)
    assert "x: {spiral: y, pitch: 1.5 mm, speed: 10 mm/s, radius: 5 mm, gain: 12 /s}" in \
        write_yaml(task)
    assert "wiggle psi amplitude 2 deg frequency 3 Hz" in write_task(task)


def test_the_json_of_a_constant_setpoint_has_no_expression_key() -> None:
    """A fixed setpoint's JSON is what it was before setpoints could change (goldens)."""
    state = json.loads(dsl.to_json(_task()))["states"]["approach"]["constraints"]
    assert state["z"]["expr"] == "-2 mm/s * time_in_state"
    shipped = json.loads(dsl.to_json(dsl.load(ROOT / "tasks" / "estop_button.task")))
    assert all("expr" not in c for s in shipped["states"].values()
               for c in s["constraints"].values() if isinstance(c, dict))


@pytest.mark.parametrize(("line", "message"), [
    ("move z to 1 mm/s * time_in_state * time_in_state",
     "the position setpoint of 'z' must be a length"),
    ("move z at Fz", "the velocity setpoint of 'z' must be a velocity"),
    ("move z at 1 mm/s * tiem_in_state",
     "unknown parameter or signal 'tiem_in_state' (did you mean 'time_in_state'?)"),
])
def test_a_setpoint_expression_is_typed_against_its_output(line: str, message: str) -> None:
    """Each wrong setpoint expression gives one positioned error naming what is wrong."""
    text = HEAD + STATES.replace("    move z by -2 mm/s * time_in_state\n", f"    {line}\n")
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, "t.task", "task")
    assert message in str(e.value)
    assert e.value.diagnostics[0].pos is not None


STORES = """state approach:
    force z 3 N
    hold x y phi theta psi
    store start_z = z
    store touch_fz = Fz on exit
    until Fz > 2 N -> press
    timeout 4 s -> failed
state press:
    force z touch_fz + 2 N
    move x by 1 mm/s * time_in_state
    hold y phi theta psi
    until z < start_z - 1 mm -> done
    timeout 4 s -> failed
"""


def test_stores_read_in_both_syntaxes_and_are_signals_of_the_task() -> None:
    """``store NAME = EXPR [on exit]`` in .task and ``store: ["NAME = EXPR on exit"]`` in
    YAML give one model; the names are signals with their expression's dimension, read by
    a later setpoint (read every tick) and a condition."""
    task = dsl.load_text(HEAD + STORES, "t.task", "task")
    stores = task.states["approach"].stores
    assert [(s.name, s.expr.to_text(), s.when) for s in stores] == [
        ("start_z", "z", "entry"), ("touch_fz", "Fz", "exit")]
    force = task.states["press"].constraints["z"]
    assert isinstance(force, ForceMode) and force.expr is not None
    yaml_text = write_yaml(task)
    assert '      - "touch_fz = Fz on exit"' in yaml_text
    back = dsl.load_text(yaml_text, "t.yaml", "yaml")
    assert dsl.to_json(back) == dsl.to_json(task) == dsl.to_json(
        dsl.load_text(write_task(task), "t.task", "task"))


@pytest.mark.parametrize(("edit", "message"), [
    (("store start_z = z", "store Fz = z"),
     "'Fz' is a signal of this task; a stored value needs a name of its own"),
    (("store start_z = z", "store start_z = z > 1 mm"),
     "a stored value is a quantity; 'z > 1 mm' is a condition"),
    (("until z < start_z - 1 mm", "until z < start_z - 1 N"),
     "'start_z - 1 N' subtracts a force [N] from a length [mm]"),
    # A setpoint naming a store that was called otherwise: it may be a signal or a stored
    # value, not only a parameter (it said "unknown parameter 'top_fz'; parameters are").
    (("force z touch_fz + 2 N", "force z top_fz + 2 N"),
     "unknown parameter or signal 'top_fz' (did you mean 'touch_fz'?)"),
    # Both kept on exit of one state: the first value was lost without a word.
    (("store touch_fz = Fz on exit",
      "store touch_fz = Fz on exit\n    store touch_fz = Fx on exit"),
     "'touch_fz' is stored twice on exit in state 'approach' (store[1] and this one)"),
])
def test_a_wrong_store_is_reported_where_it_is_written(edit: tuple[str, str],
                                                       message: str) -> None:
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(HEAD + STORES.replace(*edit), "t.task", "task")
    assert message in str(e.value)
    assert e.value.diagnostics[0].pos is not None


@pytest.mark.parametrize("syntax", ["task", "yaml"])
@pytest.mark.parametrize(("name", "what"), [("Fz", "a signal"), ("time_in_state", "a signal"),
                                            ("x", "a signal"), ("push", "a parameter")])
def test_a_store_named_like_a_signal_is_reported_with_the_files_other_reading_errors(
        syntax: str, name: str, what: str) -> None:
    """A store named like a signal or a parameter, in a file with an unknown unit in
    another state: both errors at once, the store's at its name. The store's was a check
    of the read task, so the reading error stopped the load first and the operator met it
    only on the next try."""
    text = "param push = 2 N\n" + HEAD + STORES.replace(
        "store start_z = z", f"store {name} = z").replace("force z 3 N", "force z 3 Nn")
    if syntax == "yaml":  # the same file in YAML, the same two mistakes
        good = "param push = 2 N\n" + HEAD + STORES
        text = write_yaml(dsl.load_text(good, "t.task", "task")).replace(
            '"start_z = z"', f'"{name} = z"').replace("force: 3 N", "force: 3 Nn")
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, f"t.{syntax}", syntax)
    unit, store = e.value.diagnostics
    assert unit.message.startswith("unknown unit 'Nn'")
    assert store.message == f"'{name}' is {what} of this task; a stored value needs a name " \
                            "of its own"
    assert store.key_path == "states.approach.store[0]"
    assert store.pos is not None and store.source_line[store.pos.col - 1:].startswith(name)


def test_a_yaml_file_with_its_outputs_after_its_states_still_knows_them_at_a_store() -> None:
    """A mapping has no order: with 'outputs:' written after 'states:', the read-time check
    of a store knew no output yet, and a store named 'Fz' was reported only once the file's
    other errors were fixed. The task's sections are read in their table's order."""
    good = write_yaml(dsl.load_text(HEAD + STORES, "t.task", "task"))
    start = good.index("\noutputs:") + 1
    end = good.index("\n", good.index("\n", start) + 1)
    while good[end + 1:end + 3] == "  ":  # the outputs' indented lines
        end = good.index("\n", end + 1)
    outputs = good[start:end + 1]
    moved = good.replace(outputs, "") + outputs
    assert dsl.load_text(moved, "t.yaml", "yaml") == dsl.load_text(good, "t.yaml", "yaml")
    text = moved.replace('"start_z = z"', '"Fz = z"').replace("force: 3 N", "force: 3 Nn")
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, "t.yaml", "yaml")
    assert [d.message[:17] for d in e.value.diagnostics] == ["unknown unit 'Nn'",
                                                             "'Fz' is a signal "]


def test_a_yaml_store_written_with_a_comparison_says_a_store_has_one_equals() -> None:
    """``top_z == z on exit`` in YAML was read as a store of ``= z`` and refused with "write
    '==' to test equality", which the author had written: now the store's own message."""
    task = dsl.load_text(HEAD + STORES, "t.task", "task")
    text = write_yaml(task).replace("start_z = z", "start_z == z", 1)
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, "t.yaml", "yaml")
    [d] = e.value.diagnostics
    assert d.message == ("a store is 'NAME = EXPRESSION' or 'NAME = EXPRESSION on exit'; got "
                         "'start_z == z'")
    assert d.hint.startswith("a store keeps a value with one '=' ('==' compares")


def test_a_task_store_written_with_a_comparison_says_a_store_has_one_equals() -> None:
    """The .task form of the same slip: at the '==', the store's form, not "unexpected '='"."""
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(HEAD + STORES.replace("store start_z = z", "store start_z == z"),
                      "t.task", "task")
    [d] = e.value.diagnostics
    assert d.message.startswith("a store keeps a value with one '='")
    assert d.source_line is not None and d.pos is not None
    assert d.source_line[d.pos.col - 1:].startswith("== z")


def test_a_constant_setpoint_may_be_arithmetic_on_quantities() -> None:
    """``move z to 3 mm + 0.5 mm`` folds to 3.5 mm (a constant: nothing per tick) and is
    written back as written, in both syntaxes."""
    text = HEAD + STATES.replace("    move z by -2 mm/s * time_in_state\n",
                                 "    move z to 3 mm + 0.5 mm\n")
    task = dsl.load_text(text, "t.task", "task")
    z = task.states["approach"].constraints["z"]
    assert isinstance(z, PositionMode) and z.expr is None
    assert z.setpoint_si == pytest.approx(0.0035)
    assert "move z to 3 mm + 0.5 mm" in write_task(task)
    assert "z: {position: 3 mm + 0.5 mm}" in write_yaml(task)
    back = dsl.load_text(write_yaml(task), "t.yaml", "yaml")
    assert dsl.to_json(back) == dsl.to_json(task)
