"""A task text kept inside another file: a sweep's ``sweep.json`` holds, at its key
``source``, the text its seeds ran (read by ``sweep --resume`` and ``learn approach``).

The text is loaded under the name of the task file it was read from, so the relative files
it names (a robot's MJCF file, a snap or observation model) are still taken from that
file's folder. A refusal of the text is placed where the text is, though: the file that
holds it, the key, and the line and column in the text
(``DIR/sweep.json: source, line 71, column 126: error: ...``). The task file at the
original path may be fine, or gone; a hand edit of the kept text is not in it.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from dsl.errors import Diagnostic, SourcePos, TaskFileError
from dsl.load import load_with_warnings, syntax_of
from dsl.model import Task
from dsl.params import ParamError
from dsl.relocate import placed


def kept_task_file(file: str, cwd: str = "") -> str:
    """The path a kept task text is read under: ``file`` as it was typed, in the folder
    ``cwd`` it was typed in (absolute) where that folder still holds the file's folder, so the
    files the text names beside it are found from wherever the reader runs; otherwise
    ``file`` as typed, from the current folder (a sweep folder copied to another machine
    or checkout, read from its project folder; or a record with no ``cwd``)."""
    if os.path.isabs(file) or not cwd:
        return file
    there = Path(cwd, file)
    return str(there) if there.parent.is_dir() else file


@dataclass(frozen=True)
class EmbeddedTask:
    """``text``, a task's text, kept in the file ``host`` at its key ``key``; ``file``, the
    task file it was read from (its syntax by the suffix, its folder for relative files)."""

    text: str
    file: str
    host: str
    key: str

    def load(self, params: Mapping[str, str] | None = None) -> tuple[Task, list[Diagnostic]]:
        """The task and its warnings, as :func:`dsl.load.load_with_warnings` gives them
        (``params``: ``--param`` overrides); its diagnostics placed in ``host``."""
        try:
            task, warnings = load_with_warnings(self.text, self.file, syntax_of(self.file),
                                                params)
        except ParamError:  # the override's, placed in no file: a sweep words it as its key
            raise
        except TaskFileError as e:
            raise TaskFileError(self.placed(e.diagnostics)) from None
        return task, self.placed(warnings)

    def placed(self, diags: list[Diagnostic], task: Task | None = None) -> list[Diagnostic]:
        """``diags`` of the text moved into ``host`` at ``key``; one found after the load
        (the scene, the robot model: positioned at its block, with a key path) first put
        at its key with ``task``'s source map, as :mod:`dsl.relocate` does for a file. A
        diagnostic about another file (a robot's MJCF file) stays as it is."""
        source = task.source_map if task is not None else None
        text = self.text.removeprefix("\ufeff")
        return [self._moved(d) for d in placed(diags, self.file, text, source)]

    def _moved(self, d: Diagnostic) -> Diagnostic:
        if d.pos is None or d.pos.file != self.file or d.pos.key:
            return d
        return dataclasses.replace(d, pos=SourcePos(self.host, d.pos.line, d.pos.col,
                                                    self.key))


__all__ = ["EmbeddedTask", "kept_task_file"]
