"""Notes on the learned model files a task names that were learned on another task.

A snap model (``snap(model="...")``) and an approach model (``move ... profile "..."``)
record the task of the sweep they were learned from (:mod:`learn.provenance`). A task that
names a model learned on another task, or on another text of itself, may be right to: the
shipped ``tasks/estop_button_fast.task`` uses profiles learned on its twin without them
(``estop_button_fast_plain``, docs/approach.md), on purpose, and a faster design of a task
may keep its snap model. So this is no refusal and no warning (``check --strict`` passes):
a note, at the model's path in the task file, naming the model, the task it was learned on
and this one, and what has to hold for the model to fit. Another text that reads as the
same task (its twin in the other syntax, other comments: the model's record of the task as
read, :func:`learn.provenance.task_sha256`, or for an older model :func:`_reads_as_this`)
gets none, from any folder or checkout.
``check``, ``explain`` and ``run`` print them. A model that records no task (an older one)
gets none: there is nothing to compare, and a note on every run of such a model would say
nothing the operator can act on.

A model file that cannot be read gets no note either: ``check`` and ``run`` refuse it
with its own error (:mod:`snapfit.model_files`).
"""

from __future__ import annotations

import functools
from pathlib import Path

import dsl
from dsl.bounded_files import RefusedFileError, read_file
from dsl.builder.caller import source_line
from dsl.errors import Diagnostic, SnapfitError, SourcePos
from dsl.limits import MAX_FILE_BYTES
from dsl.model import Task
from learn.approach import load_model
from learn.errors import ModelError
from learn.provenance import Difference, LearnedOn, task_sha256, text_sha256
from learn.snap_model import SnapModel
from runtime.profiles import ProfileRef, profile_refs
from runtime.snap_models import model_path, model_refs

SEVERITY = "note"
"""The severity the notes are rendered with (``file:line:col: note: ...``)."""


def _text(path: Path | str) -> str | None:
    """The text of the task file ``path``, read within bounds (never a pipe or a device:
    :func:`dsl.bounded_files.read_file`); None if it cannot be read."""
    try:
        return read_file(path, "a task file", MAX_FILE_BYTES, "a task file").decode("utf-8")
    except (RefusedFileError, UnicodeDecodeError):
        return None


def task_text_sha256(task: Task) -> str | None:
    """The sha256 of the text of the file ``task`` was read from, as a model records it
    (:func:`learn.provenance.text_sha256`); None for a task without a file, or one that
    can no longer be read."""
    if task.pos is None or not task.pos.file:
        return None
    text = _text(task.pos.file)
    return None if text is None else text_sha256(text)


def _reads_as_this(learned: LearnedOn, task: Task) -> bool:
    """For a model that records no digest of its task as read (older ones): whether the
    file the model was learned on is still the text it was learned on and reads as
    ``task``'s file (both read without ``--param`` overrides; compared as loaded tasks, so
    comments, layout and the syntax do not count). A relative ``task_file`` is taken from
    the working folder, as it was recorded: found from elsewhere, the task is not known to
    be this one (a note follows, which a model recording the digest never needs)."""
    if learned.file is None or task.pos is None or not task.pos.file:
        return False
    text = _text(learned.file)
    if text is None or text_sha256(text) != learned.sha256:
        return False  # gone, unreadable, or edited since: its text is not the record
    try:
        return dsl.load(learned.file) == dsl.load(Path(task.pos.file))
    except SnapfitError:
        return False  # no longer a task: not known to be this one


class _ThisTask:
    """The task that names the models, with its two digests made on first use, once for
    all its models: its file is read again, and its model dumped, only when a model
    records a task to compare them with."""

    def __init__(self, task: Task) -> None:
        self.task = task

    @functools.cached_property
    def text_sha256(self) -> str | None:
        return task_text_sha256(self.task)

    @functools.cached_property
    def read_sha256(self) -> str:
        return task_sha256(self.task)

    def difference(self, learned: LearnedOn | None) -> Difference | None:
        """How this task differs from the task ``learned`` records, where it is worth a
        note: not for a model that records none, nor for another text that reads as the
        same task (by the recorded digest of the task as read, or for an older model by
        reading the file it was learned on again)."""
        if learned is None:
            return None
        how = learned.difference(self.task.task, self.text_sha256, self.read_sha256)
        if (how is Difference.OTHER_TEXT and learned.model_sha256 is None
                and _reads_as_this(learned, self.task)):
            return None
        return how


def _texts(learned: LearnedOn, sha256: str | None) -> str:
    """``sha256 c2e6a3af3774, this file's 1f0c33a0b2d9``: the two texts' digests."""
    return f"sha256 {str(learned.sha256)[:12]}, this file's {str(sha256)[:12]}"


def _snap_note(task: Task, written: str, learned: LearnedOn, how: Difference,
               sha256: str | None) -> tuple[str, str]:
    """The message and hint of a snap model learned on another task (or text)."""
    hint = (f"measure it on this task's runs: `assembly-run learn snap --evaluate "
            f"{model_path(task, written)} --from SWEEP`, SWEEP a sweep of this task made "
            "with --traces (docs/learning.md)")
    if how is Difference.OTHER_TASK:
        return (f"snap model '{written}' was learned on {learned.words()}, another task "
                f"than '{task.task}': it holds here if this task's snaps look like that "
                "task's", hint)
    return (f"snap model '{written}' was learned on another text of this task "
            f"({learned.words()}, {_texts(learned, sha256)}): an edit since, or the task "
            "in the other syntax; it holds if the snaps are unchanged", hint)


def _approach_note(task: Task, written: str, learned: LearnedOn, how: Difference,
                   sha256: str | None, states: list[str]) -> str:
    """The message of an approach model learned on another task (or text)."""
    searches = ", ".join(states)
    if how is Difference.OTHER_TASK:
        return (f"approach model '{written}' was learned on {learned.words()}, another "
                f"task than '{task.task}': its contact positions hold if that task's "
                f"searches are the same as this one's ({searches})")
    return (f"approach model '{written}' was learned on another text of this task "
            f"({learned.words()}, {_texts(learned, sha256)}): its contact positions hold "
            f"if the searches ({searches}) are unchanged since")


def _note(message: str, pos: SourcePos | None, key_path: str, hint: str = "") -> Diagnostic:
    return Diagnostic(message, pos, key_path, severity=SEVERITY,
                      source_line=source_line(pos), hint=hint)


def provenance_notes(task: Task) -> list[Diagnostic]:
    """A note per model file ``task`` names that was learned on another task or another
    text of this one, at the first place the task names it; in file order, the snap
    models first."""
    this = _ThisTask(task)
    notes: list[Diagnostic] = []
    seen: set[str] = set()
    for ref in model_refs(task):
        written = ref.keyword.value
        if written in seen:
            continue
        seen.add(written)
        try:
            learned = LearnedOn.of(SnapModel.load(model_path(task, written)).provenance)
        except ModelError:
            continue
        how = this.difference(learned)
        if learned is not None and how is not None:
            message, hint = _snap_note(task, written, learned, how, this.text_sha256)
            notes.append(_note(message, ref.keyword.pos, ref.key_path, hint))
    profiled: dict[str, list[str]] = {}
    first: dict[str, ProfileRef] = {}
    for pref in profile_refs(task):
        named = pref.mode.profile
        assert named is not None
        profiled.setdefault(named, []).append(pref.state)
        first.setdefault(named, pref)
    for written, states in profiled.items():
        try:
            learned = LearnedOn.of(load_model(model_path(task, written)))
        except ModelError:
            continue
        how = this.difference(learned)
        if learned is not None and how is not None:
            pref = first[written]
            notes.append(_note(_approach_note(task, written, learned, how, this.text_sha256,
                                              states),
                               pref.mode.profile_pos or pref.mode.pos, pref.key_path))
    return notes


__all__ = ["SEVERITY", "provenance_notes", "task_text_sha256"]
