"""The tree section (dsl.trees) in both syntaxes and as the designer's JSON, and its
positioned errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import dsl
from dsl.errors import TaskFileError
from dsl.load import load_with_warnings
from dsl.tree_lowering import element_state, lower_tree, settle_state
from dsl.trees import TaskTree
from dsl.yaml.elements import node_data

TREE = Path(__file__).resolve().parents[1] / "e2e" / "data" / "peg_tree.task"


def test_the_tree_reads_the_same_from_task_yaml_and_the_designers_json() -> None:
    """.task -> model -> YAML -> model and -> .task -> model are equal; the root is the
    designer's node shape {"element", "branches"} / {"result"}, and that JSON reads back."""
    task = dsl.load(TREE)
    assert dsl.load_text(dsl.write_yaml(task), "t.yaml", "yaml") == task
    assert dsl.load_text(dsl.write_task(task), "t.task", "task") == task
    assert task.tree is not None
    data = node_data(task.tree.root)
    assert data["element"] == "Downward" and data["branches"]["blocked"] == {"result": "failure"}
    again = TaskTree.model_validate({"root": json.loads(json.dumps(data)),
                                     "initial_belief": task.tree.initial_belief})
    assert again.root == task.tree.root and again.root.depth() == 3


def test_lowering_writes_two_states_per_element_and_enters_the_root() -> None:
    """Every element gets a running state and a settle state; '-> tree' goes to the
    root's element; the task is otherwise unchanged."""
    task = dsl.load(TREE)
    low = lower_tree(task)
    for el in task.elements:
        assert element_state(el) in low.states and settle_state(el) in low.states
    assert low.states["settle"].transitions[0].target == element_state("Downward")
    assert low.states[element_state("Left")].run is not None


@pytest.mark.parametrize(("old", "new", "message"), [
    ("    Downward:\n        free -> Downward:", "    Downwards:\n        free -> Downward:",
     "unknown element 'Downwards'"),
    ("belief S9 0.25,", "belief S9 0.5,", "the initial belief sums to 1.25, not 1"),
    ("                free -> failure", "                free -> maybe",
     "unknown tree result 'maybe'"),
    ("until time_in_state > 0.2 s -> tree", "until time_in_state > 0.2 s -> trees",
     "unknown state 'trees'"),
])
def test_bad_trees_are_positioned_errors(old: str, new: str, message: str) -> None:
    text = TREE.read_text(encoding="utf-8")
    assert old in text
    bad = text.replace(old, new)
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(bad, "bad.task", "task")
    rendered = "\n".join(d.render() for d in e.value.diagnostics)
    assert message in rendered
    assert all(d.pos is not None for d in e.value.diagnostics), rendered


def test_the_json_schema_takes_the_tree_and_refuses_a_bad_leaf() -> None:
    """The YAML form of the tree validates against `assembly-run schema`; a leaf that is
    neither success nor failure does not."""
    import jsonschema
    import yaml

    from dsl.schema import task_schema

    data = yaml.safe_load(dsl.write_yaml(dsl.load(TREE)))
    jsonschema.validate(data, task_schema())
    data["tree"]["root"]["branches"]["blocked"] = {"result": "maybe"}
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(data, task_schema())


def test_a_designed_document_becomes_the_tree_it_describes() -> None:
    """TaskTree.from_design reads what `assembly-run design -o OUT.json` writes (the root at
    the top level beside initial_belief, format, version and design, and per node the
    designer's own figures): model_validate of it refused format, version and the rest."""
    from dsl.trees import TaskTree

    document = {
        "format": "snapfit-designed-tree", "version": 1,
        "initial_belief": {"S5": 0.5, "S6": 0.5},
        "element": "Downward", "entropy": 1.0,
        "branches": {"blocked": {"result": "success", "belief": {"S5": 1.0}},
                     "free": {"element": "Left", "branches": {"x": {"result": "failure"}}}},
        "design": {"depth": 2},
    }
    tree = TaskTree.from_design(document, "models/peg_observation.json")
    assert tree.observations == "models/peg_observation.json"
    assert tree.initial_belief == {"S5": 0.5, "S6": 0.5}
    assert tree.root.element == "Downward" and tree.root.depth() == 2
    assert tree.root.branches["blocked"].result == "success"
    assert tree.root.branches["free"].branches["x"].result == "failure"


@pytest.mark.parametrize("syntax", ["task", "yaml"])
def test_an_unknown_element_deep_in_the_tree_is_shown_at_its_own_name(syntax: str) -> None:
    """A misspelt element two levels down was reported at the root's line, because the
    checks' key paths left out the source map's 'branches'; it is now at the name itself."""
    task = dsl.load(TREE)
    text = dsl.write_task(task) if syntax == "task" else dsl.write_yaml(task)
    lines = text.split("\n")
    second = [i for i, ln in enumerate(lines) if "Downward" in ln and (
        ln.strip().startswith("free -> Downward") or ln.strip() == "element: Downward")][1]
    lines[second] = lines[second].replace("Downward", "Dowward")
    with pytest.raises(TaskFileError) as e:
        dsl.load_text("\n".join(lines), f"bad.{syntax}", syntax)
    (d,) = e.value.diagnostics
    assert "unknown element 'Dowward'" in d.message and "did you mean 'Downward'?" in d.hint
    assert d.pos is not None and d.pos.line == second + 1
    assert d.pos.col == lines[second].index("Dowward") + 1


def test_a_tree_no_state_enters_is_warned_of_at_the_tree() -> None:
    """A settle state ending in '-> done' instead of '-> tree' passed with 0 warnings: the
    tree's elements never ran."""
    text = TREE.read_text(encoding="utf-8")
    old = "until time_in_state > 0.2 s -> tree"
    assert old in text
    _, warnings = load_with_warnings(text.replace(old, old[:-4] + "done"),
                                     "t.task", "task")
    (w,) = [d for d in warnings if "tree is unreachable" in d.message]
    assert w.severity == "warning" and w.pos is not None
    assert text.split("\n")[w.pos.line - 1].startswith("tree")
    _, none = load_with_warnings(text, "t.task", "task")
    assert not [d for d in none if "tree is unreachable" in d.message]


def test_a_transition_to_tree_without_a_tree_section_says_what_tree_is() -> None:
    """'-> tree' with no tree section was only "unknown state 'tree'; states are ..."."""
    text = TREE.read_text(encoding="utf-8")
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text[:text.index("\ntree")] + "\n", "t.task", "task")
    (d,) = [d for d in e.value.diagnostics if "unknown state 'tree'" in d.message]
    assert d.hint.startswith("'tree' enters the task's tree section, and this task has none")
