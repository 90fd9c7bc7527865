"""The task a learned model was learned on, and how another task differs from it.

A model file records the task of the sweep it was learned from: ``task``, the task's name
(its ``task`` line), ``task_file``, the file the sweep read the text from,
``task_sha256``, the sha256 of that text as the sweep's ``sweep.json`` keeps it
(:func:`text_sha256`), and ``task_model_sha256``, the sha256 of the task as read
(:func:`task_sha256`: the model, with the sweep's ``--param`` overrides, without positions or
comments), so that its twin in the other syntax, or a copy with other comments or layout,
reads as the same task from any folder and checkout, without finding the file again. A snap
model keeps them in its ``provenance``
(:mod:`learn.snap_model`), an approach model at its top level (:mod:`learn.approach`).
Older models record none of them (or no ``task_file``, or no ``task_model_sha256``): as
far as they do not, their task is unknown.

:meth:`LearnedOn.difference` is the one comparison of such a record with a task, for every
tool that makes it: ``learn snap --evaluate`` (the sweep it measures the model on),
``check``, ``explain`` and ``run`` (the task that names the model, ``snapfit.model_notes``).
"""

from __future__ import annotations

import enum
import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from dsl.model import Task


def text_sha256(text: str) -> str:
    """The sha256 a model records of a task's text (UTF-8): of the text a sweep ran, as its
    ``sweep.json`` keeps it (the file read as text: newlines as Python reads them)."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def task_sha256(task: Task) -> str:
    """The sha256 of ``task`` as read: its model as JSON with sorted keys (what task
    equality compares: no positions, no comments, not the syntax it was written in)."""
    return hashlib.sha256(json.dumps(task.model_dump(mode="json"), sort_keys=True)
                          .encode("utf-8")).hexdigest()


_SHA256_HEX = frozenset("0123456789abcdef")


def _is_sha256(value: object) -> bool:
    return isinstance(value, str) and len(value) == 64 and set(value) <= _SHA256_HEX


def record_problem(record: Mapping[str, Any], prefix: str) -> str | None:
    """What is wrong with the task a model records (``task`` a name, ``task_file`` a path,
    ``task_sha256`` and ``task_model_sha256`` 64 hexadecimal digits, each if there), in a
    message naming the key after ``prefix`` (``provenance.`` in a snap model); None if
    nothing is."""
    task = record.get("task", "")
    if not isinstance(task, str) or ("task" in record and not task):
        return (f"{prefix}task: {json.dumps(task)[:40]} is not a task's name (the task the "
                "model was learned on, as its sweep.json names it)")
    file = record.get("task_file", "")
    if not isinstance(file, str) or ("task_file" in record and not file):
        return (f"{prefix}task_file: {json.dumps(file)[:40]} is not a path (of the task file "
                "the model's sweep read, as its sweep.json names it)")
    for key, of in (("task_sha256", "of the text of the task the model was learned on"),
                    ("task_model_sha256", "of the task the model was learned on, as read")):
        if key in record and not _is_sha256(record[key]):
            return (f"{prefix}{key}: {json.dumps(record[key])[:40]} is not a sha256 (64 "
                    f"hexadecimal digits, lower case: {of})")
    return None


class Difference(enum.Enum):
    """How a task differs from the one a model was learned on."""

    OTHER_TASK = "another task"
    """Another name: another task (a twin made from it, such as a profiled copy, is one)."""
    OTHER_TEXT = "another text"
    """The same name, another text: the task edited since, or written in the other syntax."""


@dataclass(frozen=True)
class LearnedOn:
    """The task a model was learned on, as far as its file records it (each may be None)."""

    task: str | None
    file: str | None
    sha256: str | None
    model_sha256: str | None = None
    """The task as read (:func:`task_sha256`); None in older models."""

    @classmethod
    def of(cls, record: Mapping[str, Any]) -> LearnedOn | None:
        """The record's ``task``, ``task_file``, ``task_sha256`` and ``task_model_sha256``
        (a model's provenance); None when it names neither the task nor its text's sha256
        (an older model)."""
        task, file, digest, model = (record.get(k) for k in (
            "task", "task_file", "task_sha256", "task_model_sha256"))
        if task is None and digest is None:
            return None
        return cls(task if isinstance(task, str) else None,
                   file if isinstance(file, str) and file else None,
                   digest if isinstance(digest, str) else None,
                   model if isinstance(model, str) else None)

    def difference(self, task: str, sha256: str | None,
                   model_sha256: str | None = None) -> Difference | None:
        """How the task named ``task``, whose text has the sha256 ``sha256`` and which
        reads as ``model_sha256`` (:func:`task_sha256`; None: not known), differs from
        this one; None if it does not, or as far as the record tells: another text that
        reads as the same task (the twin in the other syntax) does not differ."""
        if self.task is not None and self.task != task:
            return Difference.OTHER_TASK
        if self.sha256 is not None and sha256 is not None and self.sha256 != sha256:
            if (self.model_sha256 is not None and model_sha256 is not None
                    and self.model_sha256 == model_sha256):
                return None
            return Difference.OTHER_TEXT
        return None

    def words(self) -> str:
        """``the task 'estop_button' (tasks/estop_button.task)``, or as much as is known."""
        name = f"the task '{self.task}'" if self.task is not None else "a task"
        return name + (f" ({self.file})" if self.file is not None else "")


__all__ = ["Difference", "LearnedOn", "record_problem", "task_sha256", "text_sha256"]
