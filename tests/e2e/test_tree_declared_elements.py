"""A tree task that declares only the elements its tree runs (docs/elements.md: the tree's
own elements must be declared, not every element of its observation model).

The runtime's re-planner designed from the whole observation model and picked an element
the task has no state for: ``run`` ended in an internal error (exit 3, "unknown state
'tree:Left'"). It now plans over the declared elements only.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from dsl.trees import TreeNode
from snapfit.cli import main
from snapfit.tree_wiring import declared_only, model_replanner, observation_model
from tests.paths import beside_task_models

ROOT = Path(__file__).resolve().parents[2]
PEG_TREE = ROOT / "tasks" / "peg_in_hole.task"
KEPT = ("Downward", "Right")

# The shipped tree's section replaced by a small one of the two kept elements.
SMALL_TREE = """tree observations "models/peg_observation.json":
    belief S0 1
    Downward:
        c2 -> success
        c3 -> Right:
            c4 -> Downward:
                c2 -> success
                c3 -> failure
            c5 -> failure
        c6 -> failure
"""


def _elements(node: TreeNode | None) -> set[str]:
    if node is None or node.element is None:
        return set()
    return {node.element, *(e for child in node.branches.values() for e in _elements(child))}


def _two_element_task(folder: Path) -> Path:
    """The shipped peg task with only Downward and Right declared and a tree of them."""
    lines, skipping = [], False
    for line in PEG_TREE.read_text(encoding="utf-8").split("\n"):
        if line[:1] not in ("", " "):  # a top-level line ends the block before it
            skipping = line.startswith("element ") and line.split()[1] not in KEPT
        if not skipping:
            lines.append(line)
    text = "\n".join(lines)
    text = text[:text.index("tree observations")] + SMALL_TREE
    path = folder / "two_elements.task"
    path.write_text(text, encoding="utf-8")
    return path


def test_the_replanner_plans_only_with_the_declared_elements() -> None:
    task = dsl.load(PEG_TREE)
    model = observation_model(task)
    small = task.model_copy(update={"elements": {k: task.elements[k] for k in KEPT}})
    beliefs = [{s: 1.0} for s in sorted(model.initial_belief or {"S0": 1.0})]
    beliefs += [{"S4": 1.0}, {"S2": 1.0}, {"S9": 1.0}]
    whole = model_replanner(model)
    declared = model_replanner(declared_only(model, small))
    used_whole: set[str] = set()
    for belief in beliefs:
        used_whole |= _elements(whole(belief, [], frozenset()))
        assert _elements(declared(belief, [], frozenset())) <= set(KEPT), belief
    assert used_whole - set(KEPT), "the whole model's plans use only the kept elements"


@pytest.mark.parametrize("seed", [0, 1])
def test_a_run_of_a_two_element_tree_ends_in_a_verdict_not_an_internal_error(
        tmp_path: Path, seed: int, capsys: pytest.CaptureFixture[str]) -> None:
    path = _two_element_task(beside_task_models(tmp_path))
    assert main(["check", str(path)]) == 0
    code = main(["run", str(path), "--seed", str(seed), "--out", str(tmp_path / "runs")])
    err = capsys.readouterr().err
    assert code in (0, 1), err
    assert "internal error" not in err


def test_design_designs_from_the_declared_elements(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """design refused the two-element task ('declares no element CCW, CW, Left of ...')
    though check and run take it: it now designs from the elements the task declares."""
    import json

    path = _two_element_task(beside_task_models(tmp_path))
    out = tmp_path / "tree.json"
    assert main(["design", str(path), "--observations",
                 str(path.parent / "models" / "peg_observation.json"), "--initial-belief",
                 "S0=1", "--weights", "0,1", "-o", str(out)]) == 0, capsys.readouterr().err
    document = json.loads(out.read_text(encoding="utf-8"))
    node = TreeNode.model_validate({k: document[k] for k in ("element", "branches")})
    assert _elements(node) and _elements(node) <= set(KEPT)
