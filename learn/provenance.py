"""The task a learned model was learned on, and how another task differs from it.

A model file records the task of the sweep it was learned from: ``task``, the task's name
(its ``task`` line), ``task_file``, the file the sweep read the text from, and
``task_sha256``, the sha256 of that text as the sweep's ``sweep.json`` keeps it
(:func:`text_sha256`). A snap model keeps them in its ``provenance``
(:mod:`learn.snap_model`), an approach model at its top level (:mod:`learn.approach`).
Older models record none of them (or no ``task_file``): their task is unknown.

:meth:`LearnedOn.difference` is the one comparison of such a record with a task, for every
tool that makes it: ``learn snap --evaluate`` (the sweep it measures the model on),
``check``, ``explain`` and ``run`` (the task that names the model, ``snapfit.model_notes``).
"""

from __future__ import annotations

import enum
import hashlib
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any


def text_sha256(text: str) -> str:
    """The sha256 a model records of a task's text (UTF-8): of the text a sweep ran, as its
    ``sweep.json`` keeps it (the file read as text: newlines as Python reads them)."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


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

    @classmethod
    def of(cls, record: Mapping[str, Any]) -> LearnedOn | None:
        """The record's ``task``, ``task_file`` and ``task_sha256`` (a model's provenance);
        None when it names neither the task nor its text's sha256 (an older model)."""
        task, file, digest = (record.get(k) for k in ("task", "task_file", "task_sha256"))
        if task is None and digest is None:
            return None
        return cls(task if isinstance(task, str) else None,
                   file if isinstance(file, str) and file else None,
                   digest if isinstance(digest, str) else None)

    def difference(self, task: str, sha256: str | None) -> Difference | None:
        """How the task named ``task``, whose text has the sha256 ``sha256`` (None: not
        known, a task built in Python), differs from this one; None if it does not, or as
        far as the record tells."""
        if self.task is not None and self.task != task:
            return Difference.OTHER_TASK
        if self.sha256 is not None and sha256 is not None and self.sha256 != sha256:
            return Difference.OTHER_TEXT
        return None

    def words(self) -> str:
        """``the task 'estop_button' (tasks/estop_button.task)``, or as much as is known."""
        name = f"the task '{self.task}'" if self.task is not None else "a task"
        return name + (f" ({self.file})" if self.file is not None else "")


__all__ = ["Difference", "LearnedOn", "text_sha256"]
