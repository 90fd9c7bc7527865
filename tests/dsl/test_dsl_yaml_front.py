"""dsl.yaml.front and dsl.load: YAML forms -> the task model, positions, collected errors."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

import dsl
from dsl import model as m
from dsl.chains import Translate
from dsl.control_modes import CompliantMode, ForceMode, HoldMode, PositionMode, VelocityMode
from dsl.errors import SourcePos, TaskFileError
from dsl.expression_tree import Compare, ExprNode
from dsl.node import Node
from dsl.scene_spec import Distribution
from dsl.units import ANGLE, LENGTH
from dsl.yaml.front import _TASK
from tests.model_walk import model_nodes

ROOT = Path(__file__).resolve().parents[2]
MINIMAL = (Path(__file__).parent / "data" / "minimal.yaml").read_text()
SHIPPED = "tasks/estop_button.yaml"


def _front(text: str) -> m.Task:
    from dsl.yaml.front import parse_yaml
    return parse_yaml(text, "t.yaml")[0]


def _edit(old: str, new: str) -> str:
    assert old in MINIMAL
    return MINIMAL.replace(old, new)


def test_shipped_task_reads_into_si_values() -> None:
    """The shipped file's quantities arrive in SI, the grasp error as an uncertain -z_u."""
    task = _front((ROOT / SHIPPED).read_text())
    assert task.robot.control_period_s == 0.001
    assert task.robot.limits.max_joint_speed_rad_s == pytest.approx(math.pi / 3)
    assert task.defaults.torque_gain_rad_per_s_nm == pytest.approx(math.radians(20))
    grasp = task.chains["switch"].f2_o2[1]
    assert isinstance(grasp, Translate) and grasp.uncertain
    assert grasp.axes[0].coord == "z_u" and grasp.axes[0].sign == -1
    assert task.chains["switch"].feature_coords() == ("x", "y", "z", "phi", "theta", "psi")
    assert task.scene.uncertainties["z_u"].dims == LENGTH
    assert task.scene.uncertainties["box_yaw"].dims == ANGLE
    z = task.states["fast_z_search"].constraints["z"]
    assert isinstance(z, VelocityMode) and z.velocity_si == pytest.approx(-0.04)


def test_every_model_node_has_a_source_position() -> None:
    """Each node built from YAML (expressions included) knows where it was written."""
    task = _front((ROOT / SHIPPED).read_text())
    nodes = model_nodes(task)
    assert len(nodes) > 50
    for node in nodes:
        assert isinstance(node, Node | ExprNode)
        assert node.pos is not None and node.pos.file == "t.yaml", node


def test_positions_of_quoted_conditions_skip_the_quote() -> None:
    """A condition inside double quotes points at its own first character."""
    task = _front(MINIMAL)
    tr = task.states["search"].transitions[0]
    line = MINIMAL.splitlines().index('      - "Fz > 4 N -> done"') + 1
    assert isinstance(tr.condition, Compare)
    assert tr.condition.left.pos == SourcePos("t.yaml", line, 10)
    assert tr.pos == SourcePos("t.yaml", line, 22)  # the target state


def test_transition_and_timeout_mappings_equal_the_text_forms() -> None:
    """``{when, goto}`` and ``{after, goto}`` build the same model as the arrow text."""
    text = _edit('      - "Fz > 4 N -> done"', "      - {when: Fz > 4 N, goto: done}")
    text = text.replace("    timeout: 3 s -> failed", "    timeout: {after: 3000 ms, goto: failed}")
    assert _front(text) == _front(MINIMAL)


def test_constraint_forms() -> None:
    """All constraint forms: hold, position (gain, relative), velocity, force, compliant."""
    text = _edit("      psi: hold\n", "      psi: hold\n"
                 "      x: {position: 2 mm, gain: 4 /s, relative: true}\n"
                 "      y: {force: 3 N, gain: 0.2 mm/s/N}\n"
                 "      phi: {compliant: {stiffness: 2 N m/rad, gain: 10 deg/s/(N m)}}\n"
                 "      theta: {hold: true, gain: 2 /s}\n")
    c = _front(text).states["search"].constraints
    assert c["psi"] == HoldMode()
    assert c["x"] == PositionMode(setpoint_si=0.002, gain_per_s=4.0, relative=True)
    y = c["y"]
    assert isinstance(y, ForceMode) and y.setpoint_si == 3.0
    assert y.gain_si == pytest.approx(0.0002)
    phi = c["phi"]
    assert isinstance(phi, CompliantMode) and phi.stiffness_si == 2.0
    assert c["theta"] == HoldMode(gain_per_s=2.0)


def test_output_expressions_distributions_and_home() -> None:
    """``{name: expr}`` outputs, normal and fixed uncertainties, and a home posture."""
    text = _edit("outputs: [x, y, z, phi, theta, psi]",
                 'outputs: [x, y, z, phi, theta, psi, {tilt: "phi + theta"}]')
    text = text.replace("    z_u: {uniform: [-5 mm, 5 mm]}",
                        "    z_u: {normal: [0 mm, 2 mm]}\n    box_yaw: 1 deg")
    text = text.replace("  period: 1 ms",
                        "  period: 1 ms\n"
                        "  home: [0 deg, -90 deg, 90 deg, 0 deg, 0 deg, 0 rad]")
    task = _front(text)
    assert task.outputs["tilt"].expr.to_text() == "phi + theta"
    assert task.scene.uncertainties["z_u"] == Distribution(kind="normal", params_si=(0, 0.002),
                                                           dims=LENGTH)
    assert task.scene.uncertainties["box_yaw"].kind == "fixed"
    assert task.robot.home_q_rad == pytest.approx((0, -math.pi / 2, math.pi / 2, 0, 0, 0))


def test_independent_errors_are_all_reported() -> None:
    """Errors in different sections are collected, in file order, not only the first."""
    text = _edit("  flange: flange\n", "  flange: flange\n  colour: red\n")
    text = text.replace("force: 60 N", "force: 60 mm")
    text = text.replace("{position: 25 mm}", "{position: 25 mm, speed: 3}")
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, "t.yaml")
    keys = [d.key_path for d in e.value.diagnostics]
    assert keys == ["robot.colour", "robot.limits.force",
                    "states.approach.constraints.z.speed"]


def test_the_task_syntax_fixed_in_yaml_says_how_yaml_writes_it() -> None:
    """``z_u: {fixed: 8 mm}`` (the .task syntax's ``fixed(8 mm)`` carried over): refused at
    the key, saying that YAML writes a fixed value as the bare quantity, with the value
    given; the bare quantity reads as a fixed distribution."""
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(_edit("z_u: {uniform: [-5 mm, 5 mm]}", "z_u: {fixed: 8 mm}"), "t.yaml")
    (d,) = e.value.diagnostics
    assert d.key_path == "scene.uncertainties.z_u.fixed"
    assert d.message.startswith("uncertainty 'z_u': a fixed value is written as the bare "
                                "quantity in YAML, 'z_u: 8 mm' (the .task syntax writes "
                                "'fixed(8 mm)')"), d.message
    with pytest.raises(TaskFileError) as e:  # the value as given, even in a list
        dsl.load_text(_edit("z_u: {uniform: [-5 mm, 5 mm]}", "z_u: {fixed: [3 mm]}"),
                      "t.yaml")
    assert "'z_u: 3 mm' (the .task syntax writes 'fixed(3 mm)')" in e.value.first.message
    with pytest.raises(TaskFileError) as e:  # none given: a placeholder, not an invention
        dsl.load_text(_edit("z_u: {uniform: [-5 mm, 5 mm]}", "z_u: {fixed: }"), "t.yaml")
    assert "'z_u: VALUE'" in e.value.first.message
    task = dsl.load_text(_edit("z_u: {uniform: [-5 mm, 5 mm]}", "z_u: 8 mm"), "t.yaml")
    assert task.scene.uncertainties["z_u"].kind == "fixed"


def test_load_reads_a_file_and_dumps_json_in_model_order(tmp_path: Path) -> None:
    """load() reads a path; to_json keeps the model's field order, without positions."""
    path = tmp_path / "t.yaml"
    path.write_text(MINIMAL)
    task = dsl.load(path)
    data = json.loads(dsl.to_json(task))
    assert list(data)[:4] == ["task", "version", "description", "robot"]
    assert '"pos"' not in dsl.to_json(task)


def test_a_missing_file_is_a_task_file_error(tmp_path: Path) -> None:
    """An unreadable path raises TaskFileError, not OSError; the message names the file
    and claims no line of it (none was read)."""
    with pytest.raises(TaskFileError) as e:
        dsl.load(tmp_path / "nope.yaml")
    assert e.value.first.message == (f"cannot read the task file {tmp_path / 'nope.yaml'}: "
                                     "No such file or directory")
    assert e.value.first.pos is None


def test_a_missing_file_names_the_task_file_beside_it_it_was_likely_meant(
        tmp_path: Path) -> None:
    """A typo in the file's name (`estop_buton.task`) names the task file beside it whose
    name is close; a name close to none, or another kind of file, names none."""
    (tmp_path / "estop_button.task").write_text("")
    (tmp_path / "estop_button.yaml").write_text("")
    (tmp_path / "estop_buttons.txt").write_text("")
    for typed, meant in (("estop_buton.task", "estop_button.task"),
                         ("estop_button.yml", "estop_button.yaml"), ("zzz.task", None)):
        with pytest.raises(TaskFileError) as e:
            dsl.load(tmp_path / typed)
        hint = "" if meant is None else f" (did you mean '{tmp_path / meant}'?)"
        assert e.value.first.message == (f"cannot read the task file {tmp_path / typed}: "
                                         f"No such file or directory{hint}")


def test_an_unknown_syntax_is_refused() -> None:
    """load_text names the syntaxes it knows."""
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(MINIMAL, "t", syntax="toml")
    assert e.value.first.message == "unknown syntax 'toml'; syntaxes are yaml, task"


@pytest.mark.parametrize("text", ["[1, 2]", "task: [", "- a\n- b\n", "task: x\nrobot: 3\n",
                                  "states: {a: {constraints: 3}}", "\x00"])
def test_malformed_input_never_escapes_as_another_exception(text: str) -> None:
    """Whatever the input, load_text raises TaskFileError (or returns a task)."""
    with pytest.raises(TaskFileError):
        dsl.load_text(text, "t.yaml")


def test_an_unquoted_transition_with_a_colon_says_to_quote_it() -> None:
    """``- abs(error(z)) < 0.5 mm -> search: now`` is a one-key mapping to YAML: it gave
    three errors about the keys when and goto; now one that says to quote the line."""
    text = MINIMAL.replace('      - "abs(error(z)) < 0.5 mm -> search"',
                           "      - abs(error(z)) < 0.5 mm -> search: now")
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, "c.yaml")
    [d] = e.value.diagnostics
    assert d.message.startswith("this transition holds ': ', so YAML read it as a mapping")
    assert d.key_path == "states.approach.until[0]"


def test_the_language_reference_names_the_order_the_sections_are_read_in() -> None:
    """docs/language.md lists the YAML sections in the order the reader takes them (its
    key table, dsl.yaml.front._TASK): the page must follow the table."""
    page = " ".join((ROOT / "docs" / "language.md").read_text(encoding="utf-8").split())
    listed = re.search(r"they are read in one fixed order \(([^)]*)\)", page)
    assert listed is not None
    assert re.findall(r"`(\w+)`", listed.group(1)) == list(_TASK)


@pytest.mark.parametrize(("edit", "at", "says"), [
    # The first key of a state's constraints at 5, its siblings at 6: that key is moved.
    ((93, "      x:", "     x:"), "93:6", "this key is indented by 5 spaces, the keys after it"),
    # ... or deeper, at 7.
    ((93, "      x:", "       x:"), "93:8", "this key is indented by 7 spaces, the keys after"),
    # A state's first key at 3, its siblings (after the constraints' children) at 4.
    ((91, "    description", "   description"), "91:4", "this key is indented by 3 spaces"),
    # Two of four params at 4, the other two at 2: the two are the odd ones, not the first.
    ((16, "  contact_gain", "    contact_gain"), "16:5", "this line is indented by 4 spaces"),
])
def test_the_key_out_of_line_is_the_one_blamed(edit: tuple[int, str, str], at: str,
                                               says: str) -> None:
    """An indentation error names the key to move: the mapping's first key when it alone
    is out of line with its siblings, else the line where YAML stopped."""
    lines = (ROOT / SHIPPED).read_text(encoding="utf-8").split("\n")
    line, old, new = edit
    assert lines[line - 1].startswith(old)
    lines[line - 1] = new + lines[line - 1][len(old):]
    if line == 16:  # and the next one with it
        lines[16] = "  " + lines[16]
    with pytest.raises(TaskFileError) as e:
        dsl.load_text("\n".join(lines), "t.yaml")
    d = e.value.diagnostics[0]
    assert f"{d.pos.line}:{d.pos.col}" == at and says in d.message, d.render()


@pytest.mark.parametrize(("old", "new", "said"), [
    ("z: {velocity: -8 mm/s}", "z: {velocity: }",
     "a velocity setpoint must be a quantity such as '-8 mm/s' ('-10 deg/s' for an angle), "
     "got nothing"),
    ("z: {position: 25 mm}", "z: {position: }",
     "a position setpoint must be a quantity such as '25 mm' ('10 deg' for an angle), got "
     "nothing"),
    ("limits: {force: 60 N,", "limits: {force: ,",
     "a force limit must be a quantity such as '10 N', got nothing"),
    ("timeout: 4 s -> failed", "timeout:",
     "a timeout is a time and the state it goes to, such as '2 s -> failed' (or {after: 2 s, "
     "goto: failed}), got nothing"),
])
def test_a_key_given_no_value_is_told_what_its_value_looks_like(
        old: str, new: str, said: str) -> None:
    """An empty velocity was told "a quantity such as '10 mm'" (a length, for a velocity)
    and an empty timeout "must be a name or text": each now shows a value of its kind."""
    with pytest.raises(TaskFileError) as info:
        _front(_edit(old, new))
    assert said in info.value.diagnostics[0].message
