"""TaskBuilder.build() refuses the model files a task names as check and run of a task
file do (snapfit.model_files): a missing snap model or approach profile is a TaskFileError
at the line of the call that names it, with run's message; a good one builds."""

from __future__ import annotations

import pytest

import dsl
from dsl.builder.task import TaskBuilder as TextBuilder
from dsl.errors import Diagnostic, TaskFileError
from snapfit.api import mm_s, s, snap
from snapfit.model_files import check_model_files
from tests.api.helpers import holding, next_line, small_task
from tests.paths import TASK_MODELS, TASKS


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
