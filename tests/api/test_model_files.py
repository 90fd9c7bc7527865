"""TaskBuilder.build() refuses the model files a task names as check and run of a task
file do (snapfit.model_files): a missing snap model or approach profile is a TaskFileError
at the line of the call that names it, with run's message; a good one builds."""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from dsl.builder.task import TaskBuilder as TextBuilder
from dsl.errors import Diagnostic, TaskFileError
from snapfit.api import mm_s, s, snap
from snapfit.model_files import check_model_files
from tests.api.helpers import holding, next_line, small_task
from tests.paths import TASK_MODELS, TASKS, beside_task_models


def _refusal(t: TextBuilder, line: int) -> Diagnostic:
    """build()'s one error, which must be at ``line`` of this file."""
    with pytest.raises(TaskFileError) as e:
        t.build()
    (d,) = e.value.diagnostics
    assert d.pos is not None and (d.pos.file, d.pos.line) == (__file__, line)
    return d


def test_a_missing_snap_model_is_refused_at_its_call() -> None:
    t, outs = small_task()
    st = holding(t, "push", outs)
    line = next_line()
    st.until(snap(model="no_such_snap.json"), "done")
    t.initial(st)
    d = _refusal(t, line)
    assert d.message.startswith("snap model 'no_such_snap.json': ")
    assert d.key_path == "states.push.until[1]"


def test_a_missing_approach_profile_is_refused_at_its_call() -> None:
    t, outs = small_task()
    st = t.state("approach")
    st.hold(*outs[:2], *outs[3:])
    line = next_line()
    st.move(outs[2], -5 * mm_s, profile="no_such_profile.json")
    st.until(snap(model=str(TASK_MODELS / "snap.json")), "done")
    t.initial(st)
    assert _refusal(t, line).message.startswith("approach model 'no_such_profile.json': ")


def test_the_shipped_models_build() -> None:
    """The same task naming the shipped snap model builds: the check reads the file."""
    t, outs = small_task()
    st = holding(t, "push", outs)
    st.until(snap(model=str(TASK_MODELS / "snap.json")), "done")
    st.timeout(2 * s, "failed")
    t.initial(st)
    assert str(TASK_MODELS / "snap.json") in dsl.to_json(t.build())


def test_the_tree_s_observation_model_is_read_too() -> None:
    """The third kind of model file, through the same function build() calls: the shipped
    tree task passes; naming a file that is not there is refused at the tree."""
    path = TASKS / "peg_in_hole.task"
    check_model_files(dsl.load(path))
    text = path.read_text(encoding="utf-8").replace('"models/peg_observation.json"',
                                                    '"models/no_such_observation.json"')
    with pytest.raises(TaskFileError) as e:
        check_model_files(dsl.load_text(text, str(path), "task"))
    (d,) = e.value.diagnostics
    assert d.message.startswith("no observation model at ") and d.key_path == "tree.observations"


def _tree_problems(folder: Path, syntax: str,
                   edits: list[tuple[str, str]]) -> list[Diagnostic]:
    """check_model_files' diagnostics of the shipped tree task in ``syntax`` with each
    (old, new) replaced once, written into ``folder`` beside the shipped models."""
    text = (TASKS / f"peg_in_hole.{syntax}").read_text(encoding="utf-8")
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new, 1)
    path = beside_task_models(folder) / f"peg_in_hole.{syntax}"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(TaskFileError) as e:
        check_model_files(dsl.load(path))
    return e.value.diagnostics


def _at_word(d: Diagnostic, word: str) -> None:
    """``d``'s caret is at ``word`` on its source line."""
    assert d.pos is not None and d.source_line, d
    assert d.source_line[d.pos.col - 1:].startswith(word), (d.source_line, d.pos)


def test_a_branch_label_the_observation_model_lacks_is_refused_at_the_label(
        tmp_path: Path) -> None:
    """A label the classifier never gives was a branch never taken (check passed it, and the
    run re-planned or failed where the tree meant to go on): an error at the label, with
    a did-you-mean, both for a leaf's branch and for one leading to another element."""
    leaf, node = _tree_problems(tmp_path, "task", [
        ("        c1 -> Downward:\n            c2 -> success",
         "        c1 -> Downward:\n            c22 -> success"),
        ("        c10 -> Downward:\n", "        c010 -> Downward:\n")])
    assert leaf.message == (
        "unknown label 'c22' of Downward (did you mean 'c2'?); Downward's labels in "
        "peg_observation.json are c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11, c12")
    assert leaf.key_path == "tree.root.branches.c1.branches.c22"
    _at_word(leaf, "c22 -> success")
    assert node.message.startswith("unknown label 'c010' of Downward (did you mean 'c10'?)")
    assert node.key_path == "tree.root.branches.c010"
    _at_word(node, "c010 -> Downward:")


def test_a_yaml_trees_unknown_label_is_refused_at_its_key(tmp_path: Path) -> None:
    (d,) = _tree_problems(tmp_path, "yaml", [("      c1:\n        element: Downward",
                                    "      c111:\n        element: Downward")])
    assert d.message.startswith("unknown label 'c111' of Downward (did you mean 'c11'?); ")
    assert d.key_path == "tree.root.branches.c111"
    _at_word(d, "c111:")


@pytest.mark.parametrize(("syntax", "old", "new", "word"), [
    ("task", "    belief S0 1\n", "    belief S0 0.5, S99 0.5\n", "S99 0.5"),
    ("yaml", "    S0: 1.0\n", "    S00: 1.0\n", "S00: 1.0"),
])
def test_a_tree_belief_on_a_state_the_model_does_not_name_is_refused(
        tmp_path: Path, syntax: str, old: str, new: str, word: str) -> None:
    """The router's belief follows the model's transitions and drops mass on a state the
    model does not name: a misspelt state in the tree's belief was lost, silently."""
    (d,) = _tree_problems(tmp_path, syntax, [(old, new)])
    name = word.split()[0].rstrip(":")
    assert d.message.startswith(f"unknown state '{name}' (did you mean '{name[:2]}'?); "
                                "the states peg_observation.json names (its trials' starts "
                                "and ends, and the goal) are S0, S1, "), d.message
    assert d.key_path == f"tree.initial_belief.{name}"
    _at_word(d, word)


def test_a_model_sampled_at_no_whole_number_of_periods_is_refused(tmp_path: Path) -> None:
    """The model's series are 5 ms apart; at a 2 ms control period the router would take
    every round(2.5) = 2nd tick, 4 ms, and classify series of another rate than it was
    fitted at: refused at the tree, not rounded."""
    (d,) = _tree_problems(tmp_path, "task", [("    period 1 ms  # 1 kHz\n",
                                              "    period 2 ms\n")])
    assert d.key_path == "tree.observations"
    assert d.message == ("the observation model peg_observation.json samples its series "
                         "every 5 ms, not a whole number, from 1 to 10,000, of the robot's "
                         "control periods (2 ms): learn it from trials at this period "
                         "(assembly-run prepare)")


def test_what_build_refuses_beyond_the_text_is_placed_at_the_call_at_fault() -> None:
    """A model-file refusal of a builder task (an unknown tree label, say) came with its
    key path and no position, though every other builder error is at the user's line: it
    is now placed by the builder's record, as the text's own problems are."""

    class Refusing(TextBuilder):
        def _check_runnable(self, task: dsl.Task) -> None:
            raise TaskFileError([Diagnostic("a refusal found beyond the text", None,
                                            key_path="states.hold.constraints.x")])

    t, outs = small_task(Refusing)
    t.initial(holding(t, "hold", outs))
    with pytest.raises(TaskFileError) as e:
        t.build()
    (d,) = e.value.diagnostics
    assert d.pos is not None and d.source_line.strip() == "st.hold(*outs)", d  # x is held
