"""What both readers share: one file's diagnostics, collected as the file is read.

A reader records a diagnostic where it finds a mistake and raises the :class:`Skip` it is
handed back, which unwinds the statement at hand only: the rest of the file is still read,
so one run of ``check`` reports every mistake.
"""

from __future__ import annotations

from dsl.errors import Diagnostic, Problem, SourcePos, TaskFileError, retagged


class Skip(Exception):
    """The statement or value at hand is wrong; its diagnostic is recorded already."""


class Collector:
    """The diagnostics of one file (``diags``), in the order they were found."""

    diags: list[Diagnostic]

    def record(self, pos: SourcePos | None, message: str | Problem, path: str,
               hint: str = "") -> Skip:
        """Record ``message`` at ``pos`` (``path``: its key path); return the Skip to raise."""
        why = Problem.of(message)
        self.diags.append(why.at(pos, path, hint))
        return Skip(why.message)

    def absorb(self, err: TaskFileError, path: str) -> Skip:
        """Take over the diagnostics of an error raised by a sub-parser (expressions)."""
        self.diags.extend(retagged(err.diagnostics, path))
        return Skip(str(err))


__all__ = ["Collector", "Skip"]
