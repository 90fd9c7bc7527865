"""Reading back the ``trace.csv`` a run writes (``runtime.trace``): the one bound of what
such a file may be (a regular file of at most :data:`MAX_TRACE_BYTES`, UTF-8), for both
its readers, ``learn`` (a sweep's traces, :mod:`learn.traces`) and ``run --from`` (the
rows before a snapshot, :func:`runtime.trace.read_rows`). A pipe there is refused, never
waited on, and each refusal is worded as a JSON file's is (:mod:`dsl.bounded_files`).
"""

from __future__ import annotations

from pathlib import Path

from dsl.bounded_files import RefusedFileError, read_file
from dsl.json_files import refusal

MAX_TRACE_BYTES = 1024 * 1024 * 1024
"""The largest trace.csv read [bytes]. A run writes one row a control period (1 ms at the
least) for at most ``runtime.run_options.MAX_EPISODE_S`` (120 s): 120,000 rows. A row of
the shipped e-stop task's trace is about 665 bytes (53 columns: its 9.5 s run writes
6.3 MB), so its longest run would be 80 MB; 1 GiB leaves room for rows three times as
wide (more joints, outputs, estimators, stored values) and a resumed run's rows before."""

WHAT = "a trace"
"""A trace.csv as a refusal names it (``a folder, not a trace``)."""


def read_trace_text(path: Path | str, missing: str = "") -> str:
    """The text of the trace.csv ``path``; every refusal a :class:`RefusedFileError` whose
    message says why, without the path: :func:`dsl.bounded_files.read_file`'s (``a
    folder, not a trace``, ``not a regular file (...)``, ``... bytes, more than the
    1,073,741,824 a trace may have``, ``missing`` for a file not there if given; the OS's
    refusals an :class:`dsl.bounded_files.OsRefusedFileError`), or ``not UTF-8 text (byte
    0xff at 12)``."""
    data = read_file(path, WHAT, MAX_TRACE_BYTES, WHAT, missing)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise RefusedFileError(str(refusal(e))) from None


__all__ = ["MAX_TRACE_BYTES", "WHAT", "read_trace_text"]
