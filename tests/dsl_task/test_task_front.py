"""dsl.text.front and dsl.load: the .task syntax -> the very same task model as YAML."""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from dsl.errors import TaskFileError
from dsl.expression_tree import ExprNode
from dsl.text.front import parse_task
from tests.model_walk import model_nodes

ROOT = Path(__file__).resolve().parents[2]
TASKS = sorted((ROOT / "tasks").glob("*.task"))
SHIPPED = ROOT / "tasks" / "estop_button.task"


def _rel(path: Path) -> str:
    return path.relative_to(ROOT).as_posix()


def test_there_is_a_shipped_task_file() -> None:
    """tasks/ holds at least the e-stop task in the .task syntax."""
    assert SHIPPED in TASKS


@pytest.mark.parametrize("path", TASKS, ids=[p.stem for p in TASKS])
def test_each_shipped_task_file_loads_without_warnings(path: Path) -> None:
    """Every tasks/*.task parses, passes every check and gives no warning."""
    _, warnings = dsl.load_with_warnings(path.read_text(encoding="utf-8"), _rel(path), "task")
    assert [w.render() for w in warnings] == []


@pytest.mark.parametrize("path", TASKS, ids=[p.stem for p in TASKS])
def test_task_and_yaml_of_one_task_give_the_same_model(path: Path) -> None:
    """A .task file and the .yaml of the same name build equal models, and the JSON dumps
    (what `check --json` prints) are the same text, key order included."""
    yaml_path = path.with_suffix(".yaml")
    if not yaml_path.exists():
        pytest.skip(f"{_rel(path)} has no YAML twin")
    from_task, from_yaml = dsl.load(path), dsl.load(yaml_path)
    assert from_task == from_yaml
    assert dsl.to_json(from_task) == dsl.to_json(from_yaml)


def test_load_picks_the_syntax_by_extension(tmp_path: Path) -> None:
    """dsl.load reads .task as the task syntax, and .yaml/.yml as YAML."""
    text = SHIPPED.read_text(encoding="utf-8")
    (tmp_path / "t.task").write_text(text, encoding="utf-8")
    assert dsl.load(tmp_path / "t.task") == dsl.load(SHIPPED)
    (tmp_path / "t.yml").write_text(text, encoding="utf-8")
    with pytest.raises(TaskFileError):
        dsl.load(tmp_path / "t.yml")


def test_every_node_of_the_shipped_task_has_a_position_in_its_file() -> None:
    """Each model and expression node carries a SourcePos inside the .task file."""
    task, _ = parse_task(SHIPPED.read_text(encoding="utf-8"), "e.task")
    nodes = model_nodes(task)
    assert len(nodes) > 100
    lines = SHIPPED.read_text(encoding="utf-8").split("\n")
    for node in nodes:
        assert node.pos is not None, type(node).__name__  # type: ignore[attr-defined]
        pos = node.pos  # type: ignore[attr-defined]
        assert pos.file == "e.task" and 1 <= pos.line <= len(lines)
        assert 1 <= pos.col <= len(lines[pos.line - 1])
    assert any(isinstance(n, ExprNode) for n in nodes)


def test_transitions_and_timeouts_sit_at_their_target_name() -> None:
    """A transition's and a timeout's position is the target state's name, as in YAML."""
    text = SHIPPED.read_text(encoding="utf-8")
    task, _ = parse_task(text, "e.task")
    lines = text.split("\n")
    state = task.states["fast_z_search"]
    for node, name in [(state.transitions[0], "slow_z_search"), (state.timeout, "failed")]:
        assert node is not None and node.pos is not None
        assert lines[node.pos.line - 1][node.pos.col - 1:].startswith(name)


def test_constraints_may_share_a_line_and_come_in_any_order() -> None:
    """`move z at ..., hold x y` on one line reads as the same constraints, in output order."""
    text = SHIPPED.read_text(encoding="utf-8")
    old = "    move z at -40 mm/s\n    hold x y phi theta psi\n"
    assert old in text
    task = dsl.load_text(text.replace(old, "    hold psi theta phi y x, move z at -40 mm/s\n"),
                         "e.task", "task")
    assert task == dsl.load(SHIPPED)
    assert list(task.states["fast_z_search"].constraints) == ["x", "y", "z", "phi", "theta",
                                                              "psi"]


def test_statements_may_share_a_line_with_semicolons() -> None:
    """`flange flange; ft_sensor ft_sensor; period 1 ms` is three robot statements."""
    text = SHIPPED.read_text(encoding="utf-8")
    old = ("    flange flange  # site at the tool flange (o2)\n"
           "    ft_sensor ft_sensor  # site of the wrist force/torque sensor\n"
           "    period 1 ms  # 1 kHz, like a KUKA FRI or Franka FCI cell\n")
    assert old in text
    new = "    flange flange; ft_sensor ft_sensor; period 1 ms\n"
    assert dsl.load_text(text.replace(old, new), "e.task", "task") == dsl.load(SHIPPED)


def test_independent_errors_in_two_blocks_are_all_reported() -> None:
    """A syntax error in the robot block and another in a state are both reported, in
    file order, each at its own line."""
    text = SHIPPED.read_text(encoding="utf-8")
    text = text.replace("    joints ", "    joint ").replace("-> slow_z_search", "")
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, "e.task", "task")
    lines = [d.pos.line for d in e.value.diagnostics if d.pos is not None]
    assert len(lines) == 2 and lines == sorted(lines)
    assert "unknown keyword 'joint'" in e.value.diagnostics[0].message
    assert "'->' is missing" in e.value.diagnostics[1].message


def test_malformed_inputs_raise_task_file_errors_with_positions() -> None:
    """A few hostile inputs: each is a TaskFileError whose diagnostics all have positions."""
    for text in ["", "\x00", "task", "robot:\n", "state a:\n\tmove z to 1 mm\n", '"', "(((",
                 "task x\nstate s:\n    until -> a\n", "   task x\n", "task x v1 \"\\q\"\n",
                 # found by the fuzz campaign: no line starts a block
                 " Snap a switch\n#\n# a comment\n"]:
        with pytest.raises(TaskFileError) as e:
            dsl.load_text(text, "t.task", "task")
        assert all(d.pos is not None for d in e.value.diagnostics), text


@pytest.mark.parametrize(("path", "old", "new"), [
    (SHIPPED, "    until Fx > 3 N -> rotate_theta\n", "    until Fx > 3 N ->\n"),
    (SHIPPED, "    until Fx > 3 N -> rotate_theta\n", "    until Fx > 3 N ->  # the wall\n"),
    (SHIPPED, "    timeout 2 s -> failed\n", "    timeout 2 s ->\n"),
    (ROOT / "tasks" / "peg_elements.task", "    run Downward -> rest_downward\n",
     "    run Downward ->\n"),
])
def test_a_line_that_ends_at_its_arrow_asks_for_the_state(path: Path, old: str,
                                                          new: str) -> None:
    """'until Fy > 3 N ->' with nothing after the arrow: the YAML reader's words ("the text
    ends after '->'; name the state to go to"), not "the line ends early; expected a name",
    at the end of the line's code."""
    text = path.read_text(encoding="utf-8")
    assert old in text
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text.replace(old, new, 1), "e.task", "task")
    (d,) = e.value.diagnostics
    assert d.message == "the line ends after '->'; name the state to go to"
    assert d.pos is not None and d.pos.col == len(new.split("#")[0].rstrip()) + 1
