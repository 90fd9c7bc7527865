"""dsl.embedded: a task text kept in another file (a sweep's sweep.json) is refused where
the text is (the file that holds it, the key, the line and column in the text), never at
the task file it was read from, which may be fine; a text that loads keeps that file's name
(its relative files are taken from its folder)."""

from __future__ import annotations

from pathlib import Path

import pytest

from dsl.embedded import EmbeddedTask, kept_task_file
from dsl.errors import Diagnostic, SourcePos, TaskFileError
from dsl.params import ParamError
from tests.paths import TASKS

TASK = TASKS / "estop_button.task"
HOST = "sweeps/s/sweep.json"


def _kept(text: str) -> EmbeddedTask:
    return EmbeddedTask(text, str(TASK), HOST, "source")


def _line_col(text: str, token: str) -> tuple[int, int]:
    """(line, column), 1-based, of the first ``token`` in ``text``."""
    lines = text.splitlines()
    line = next(i for i, t in enumerate(lines) if token in t)
    return line + 1, lines[line].index(token) + 1


def test_a_refusal_of_the_kept_text_is_placed_in_its_host_at_the_key() -> None:
    """An unknown state in the kept text was reported at tasks/estop_button.task:71:126,
    a file with no such mistake; now at the host, its key and the line in the text."""
    text = TASK.read_text(encoding="utf-8").replace("-> fast_z_search", "-> nowhere", 1)
    with pytest.raises(TaskFileError) as caught:
        _kept(text).load()
    first = caught.value.first
    line, col = _line_col(text, "-> nowhere")
    assert first.pos == SourcePos(HOST, line, col + 3, "source")
    assert str(caught.value).startswith(f"{HOST}: source, line {line}, column {col + 3}: "
                                        "error: unknown state 'nowhere'; states are ")
    assert "-> nowhere" in first.source_line
    assert str(TASK) not in str(caught.value)


def test_a_refusal_found_after_the_load_is_placed_at_its_key_in_the_host() -> None:
    """A scene check's diagnostic (at its block, with a key path) goes to the key's
    value in the kept text, with its line for the caret; one about another file (a
    robot's MJCF file) is left as it is."""
    text = TASK.read_text(encoding="utf-8")
    kept = _kept(text)
    task = kept.load()[0]
    assert task.pos is not None and task.pos.file == str(TASK)  # relative files: its folder
    late = Diagnostic("slot must be a whole number from 1 to 5", task.scene.pos,
                      "scene.params.slot")
    other = Diagnostic("no body 'x'", SourcePos("arm.xml", 3, 1), "robot.flange")
    moved, kept_other = kept.placed([late, other], task)
    line, col = _line_col(text, "slot=3")
    assert moved.pos == SourcePos(HOST, line, col, "source")
    assert "slot=3" in moved.source_line
    assert kept_other == other


def test_an_override_error_stays_a_param_error() -> None:
    """A sweep words a --param refusal as its manifest's key: the type is kept."""
    with pytest.raises(ParamError):
        _kept(TASK.read_text(encoding="utf-8")).load({"contact_force": "3 mm"})


def test_a_task_file_position_reads_as_before() -> None:
    assert str(SourcePos("t.task", 3, 7)) == "t.task:3:7"
    assert str(SourcePos(HOST, 3, 7, "source")) == f"{HOST}: source, line 3, column 7"


def test_a_kept_file_is_read_as_from_the_folder_it_was_typed_in_where_that_is_here(
        tmp_path: Path) -> None:
    """sweep.json keeps the file as typed and the folder it was typed in (cwd)."""
    (tmp_path / "tasks").mkdir()
    assert kept_task_file("tasks/a.task", str(tmp_path)) == str(tmp_path / "tasks" / "a.task")
    # copied elsewhere: that folder is not on this machine, so as typed (from here)
    assert kept_task_file("tasks/a.task", str(tmp_path / "gone")) == "tasks/a.task"
    assert kept_task_file("tasks/a.task") == "tasks/a.task"  # an older record: no cwd
    assert kept_task_file("/abs/a.task", str(tmp_path)) == "/abs/a.task"
