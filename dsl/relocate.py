"""Positions for diagnostics found after loading: the key the problem is about, its line.

The checks that need the simulator or the solver (``snapfit``: the scene's parameters, the
robot model's sites, the scene's frames) see only the loaded :class:`~dsl.model.Task`,
whose nodes keep the position of their block (``scene estop_box ...``, ``robot ur5e:``),
not of each key. :func:`relocated` moves each such diagnostic to the key path it names
(``scene.params.slot`` -> the ``slot=6`` it is about) with the source map the load kept
(``dsl.load.loaded``: the task last loaded from the file, :attr:`~dsl.model.Task.source_map`),
and gives it the source line for the caret, as the load's own errors have. :func:`placed`
does it for a text and its source map given (a task text kept in another file:
:mod:`dsl.embedded`).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from dsl.errors import Diagnostic
from dsl.load import loaded
from dsl.source_map import SourceMap


def relocated(diags: list[Diagnostic], path: str | Path) -> list[Diagnostic]:
    """``diags`` of the task file at ``path``, each one without a source line placed at
    its key path's position (when the file records it) and given its source line."""
    if all(d.source_line for d in diags):
        return diags  # the load's own diagnostics: already at their tokens
    task = loaded(path)
    if task is None:
        return diags  # never read as a task (missing, a pipe): nothing to place them in
    try:
        text = Path(path).read_text(encoding="utf-8").removeprefix("\ufeff")
    except (OSError, UnicodeError):
        return diags
    return placed(diags, str(path), text, task.source_map)


def placed(diags: list[Diagnostic], file: str, text: str,
           source: SourceMap | None) -> list[Diagnostic]:
    """``diags`` of the task ``text`` read as ``file``, each one without a source line
    placed at its key path's position (when ``source`` records it) and given its line of
    ``text``; a diagnostic about another file (a robot's MJCF file) as it is."""
    lines = text.splitlines()
    out = []
    for d in diags:
        pos = d.pos
        if d.pos is not None and d.pos.file != file:
            out.append(d)  # about another file (a robot's MJCF file)
            continue
        if not d.source_line and d.key_path and source is not None:
            pos = source.find(d.key_path) or pos
        if d.source_line or pos is None or not 1 <= pos.line <= len(lines):
            out.append(d)
            continue
        out.append(dataclasses.replace(d, pos=pos, source_line=lines[pos.line - 1]))
    return out
