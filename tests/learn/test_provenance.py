"""learn.provenance: the task a model records, checked on read, and compared with a task."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

import dsl
from learn.approach import load_model
from learn.errors import ApproachModelError
from learn.provenance import Difference, LearnedOn, record_problem, task_sha256
from tests.paths import TASK_MODELS, TASKS


def test_the_task_as_read_is_the_same_for_both_syntaxes_and_from_any_folder(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """task_sha256 digests what task equality compares: the twin in the other syntax has
    the same; a --param override that changes a value has another."""
    here = task_sha256(dsl.load(TASKS / "estop_button.task"))
    assert task_sha256(dsl.load(TASKS / "estop_button.yaml")) == here
    monkeypatch.chdir(tmp_path)
    assert task_sha256(dsl.load(TASKS / "estop_button.yaml")) == here
    assert task_sha256(dsl.load(TASKS / "estop_button.task",
                                {"contact_force": "4 N"})) != here


def test_another_text_that_reads_as_the_same_task_does_not_differ() -> None:
    learned = LearnedOn("t", None, "a" * 64, "b" * 64)
    assert learned.difference("t", "c" * 64, "b" * 64) is None
    assert learned.difference("t", "c" * 64, "d" * 64) is Difference.OTHER_TEXT
    assert learned.difference("t", "c" * 64) is Difference.OTHER_TEXT  # not known: differs
    assert learned.difference("u", "a" * 64, "b" * 64) is Difference.OTHER_TASK
    assert LearnedOn.of({"task": "t", "task_sha256": "a" * 64}) == LearnedOn(
        "t", None, "a" * 64, None)


@pytest.mark.parametrize(("key", "value", "says"), [
    ("task", 5, "task: 5 is not a task's name"),
    ("task_file", "", 'task_file: "" is not a path'),
    ("task_model_sha256", "abc", 'task_model_sha256: "abc" is not a sha256'),
])
def test_a_hand_edited_record_is_refused_in_an_approach_model(
        key: str, value: Any, says: str, tmp_path: Path) -> None:
    """The approach model's task fields are checked as the snap model's are (one rule:
    record_problem), not taken as they come into a note's words."""
    model = json.loads((TASK_MODELS / "approach.json").read_text(encoding="utf-8"))
    model[key] = value
    path = tmp_path / "approach.json"
    path.write_text(json.dumps(model), encoding="utf-8")
    with pytest.raises(ApproachModelError) as info:
        load_model(path)
    assert info.value.reason.startswith(says), info.value.reason
    assert record_problem(model, "")  # the same words, the one rule


def test_evaluate_on_a_sweep_of_the_yaml_twin_is_no_other_task(tmp_path: Path) -> None:
    """learn snap --evaluate's note compares the task as read too: a model learned on the
    .task file, measured on a sweep of its .yaml twin, gets no "another text" note."""
    from learn.snap import other_task_note
    from learn.snap_model import SnapModel
    from learn.sweep_manifest import MANIFEST, Manifest, read_manifest
    from learn.traces import SweepRuns

    def sweep(folder: Path, name: str) -> SweepRuns:
        text = (TASKS / name).read_text(encoding="utf-8")
        made = Manifest(task="estop_button", file=str(TASKS / name), source=text, seeds=(),
                        vary=(), traces=True)
        folder.mkdir()
        (folder / MANIFEST).write_text(json.dumps(made.to_json()), encoding="utf-8")
        return SweepRuns(folder, read_manifest(folder), [], (), 0)

    model = SnapModel.load(TASK_MODELS / "snap.json")
    model.provenance.update(task="estop_button",
                            task_sha256=sweep(tmp_path / "a", "estop_button.task")
                            .manifest.source_sha256,
                            task_model_sha256=task_sha256(dsl.load(TASKS / "estop_button.task")))
    assert other_task_note(model, sweep(tmp_path / "b", "estop_button.yaml")) is None
    del model.provenance["task_model_sha256"]  # an older model: the texts differ, noted
    assert "another text" in str(other_task_note(model, sweep(tmp_path / "c",
                                                               "estop_button.yaml")))
