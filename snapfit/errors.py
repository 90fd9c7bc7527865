"""What the tools' exit codes mean, and the errors of the wiring layer sorted by them.

- 2, bad input: something the user can fix in the task file or on the command line. The
  errors of that kind are :class:`dsl.errors.TaskFileError` (the task file, with positions),
  :class:`solver.errors.SolverError` (a task that, as written, cannot be compiled) and
  :class:`UsageError` (a command-line value, a path given that cannot be read or written).
- 3, failure: the simulator or the program itself failed (a :class:`sim.SimError` that no
  task file caused, :class:`InternalError`, any unexpected exception). The message is one
  line; the traceback goes to a file (:func:`write_traceback`) that the message names.
- 130, interrupted (Ctrl-C, as shells report a SIGINT): the command says what it kept.

Every error raised on purpose still derives from the one root
:class:`dsl.errors.SnapfitError`; this module only says which ones are the user's to fix.
"""

from __future__ import annotations

import os
import sys
import tempfile
import traceback
from pathlib import Path

from dsl.errors import SnapfitError

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_INTERRUPTED = 0, 1, 2, 3, 130
EXIT_PIPE_CLOSED = 141
"""The reader of standard output went away (``... --json | head``): 128 + SIGPIPE, what a
shell reports for a program the closed pipe stopped. Nothing is printed about it."""

TRACEBACK_FILE = "error.txt"
"""Name of the traceback file in a run folder."""

PROG = "assembly-run"
"""The command's name: the prefix of every line it prints about itself (an error, a warning,
an interruption), so that such a line says which program it comes from."""


class UsageError(SnapfitError):
    """A command-line value or a path the user gave cannot be used (exit 2)."""


class InternalError(SnapfitError):
    """The simulator or snapfit itself failed while doing what was asked (exit 3).

    ``run_dir``: the run folder the failure happened in, where the traceback is written;
    ``None`` before a run folder exists. The cause is chained (``raise ... from``).
    """

    def __init__(self, message: str, run_dir: Path | None = None) -> None:
        self.run_dir = run_dir
        super().__init__(message)


def write_traceback(error: BaseException, run_dir: Path | None) -> Path:
    """Write the full traceback of ``error`` (its causes included) and return the file.

    Into ``run_dir/error.txt`` when a run folder exists and takes it; otherwise (or when
    that write fails) into a new temporary file, which is never overwritten.
    """
    text = "".join(traceback.format_exception(error))
    if run_dir is not None:
        path = run_dir / TRACEBACK_FILE
        try:
            with path.open("x", encoding="utf-8") as f:
                f.write(text)
            return path
        except OSError:
            pass  # a full disk or a removed folder: the temporary file below still works
    fd, name = tempfile.mkstemp(prefix="assembly-run-error-", suffix=".txt")
    with os.fdopen(fd, "w", encoding="utf-8") as f:
        f.write(text)
    return Path(name)


def one_line(error: BaseException) -> str:
    """The first line of an error's message, with its type where the message is empty."""
    text = str(error).strip()
    return text.splitlines()[0] if text else type(error).__name__


def report_interrupted(detail: str | None = None) -> int:
    """Say on stderr that the command was interrupted, in the one line every command prints
    for it: ``assembly-run: interrupted``, then ``: detail`` (what was kept or removed, how
    to go on) when there is one. The line starts on a line of its own (after the
    terminal's ``^C`` or a progress bar). Return the exit code of an interruption."""
    print(f"\n{PROG}: interrupted" + ("" if detail is None else f": {detail}"), file=sys.stderr)
    return EXIT_INTERRUPTED
