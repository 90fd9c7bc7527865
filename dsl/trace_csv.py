"""Reading back the ``trace.csv`` a run writes (``runtime.trace``), for both its readers,
``learn`` (a sweep's traces, :mod:`learn.traces`) and ``run --from`` (the rows before a
snapshot, :func:`runtime.trace.read_rows`): the one bound of what such a file may be (a
regular file of at most :data:`MAX_TRACE_BYTES`, UTF-8; a pipe there is refused, never
waited on, and each refusal is worded as a JSON file's is, :mod:`dsl.bounded_files`), and
the one parser of its text (:func:`trace_numbers`: the header row checked against
``trace.json``'s columns, the numbers of the columns asked, each defect named by its line
and column).
"""

from __future__ import annotations

import csv
import io
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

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


class DamagedTraceError(RefusedFileError):
    """A trace.csv that was read but is no trace of the columns its ``trace.json`` names:
    the message says why, and where (the line, the column), without the path."""


def _short(cell: str) -> str:
    """A cell as a message quotes it: its repr, cut at 80 characters."""
    text = repr(cell)
    return text if len(text) <= 80 else text[:77] + "..."


def _check_header(header: list[str], columns: Sequence[str]) -> None:
    """Refuse a header row that is not trace.json's ``columns``: the numbers would be read
    under the wrong names."""
    columns = list(columns)
    if header == columns:
        return
    if not header:
        raise DamagedTraceError("empty: no header row (a run's trace starts with one naming "
                                "its columns)")
    at = next((i for i, (a, b) in enumerate(zip(header, columns, strict=False)) if a != b),
              None)
    if at is not None:
        raise DamagedTraceError(f"column {at + 1} of the header row is {header[at]!r} where "
                                f"trace.json's columns have {columns[at]!r}: the two files "
                                "are not of one trace")
    extra = (f"from column {len(header) + 1}: {', '.join(columns[len(header):][:4])}"
             if len(header) < len(columns) else
             f"column {len(columns) + 1} is {header[len(columns)]!r}")
    raise DamagedTraceError(f"the header row has {len(header)} columns where trace.json's "
                            f"columns have {len(columns)} ({extra}): the two files are not "
                            "of one trace")


def _loadtxt_number(cell: str) -> bool:
    """Whether ``np.loadtxt`` reads ``cell`` as a float: as ``float()`` does, but not the
    digit separator ``_`` (``1_0``) that ``float()`` takes."""
    if "_" in cell:
        return False
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _row_problem(text: str, columns: Sequence[str], wanted: Sequence[str]) -> str:
    """Where and why ``np.loadtxt`` refused the trace ``text``, found again row by row (only
    on a refusal: this is slow): a row with too few cells (a run killed as it wrote), a
    cell that is no number."""
    at = [list(columns).index(name) for name in wanted]
    try:
        # Quotes kept in their cells, as np.loadtxt reads them: '"1"' is no number there.
        reader = csv.reader(io.StringIO(text, newline=""), quoting=csv.QUOTE_NONE)
        next(reader, None)
        for line, row in enumerate(reader, start=2):
            if not row:
                continue  # a blank line: np.loadtxt skips it
            if len(row) < len(columns):
                return (f"line {line} has {len(row)} cells where the header has "
                        f"{len(columns)}")
            for name, i in zip(wanted, at, strict=True):
                if not _loadtxt_number(row[i]):
                    return f"column {name}, line {line}: {_short(row[i])} is not a number"
    except csv.Error as e:
        return f"not a trace as a run writes it ({e})"
    return "not a trace as a run writes it"


def _ragged_row(text: str, cells: int) -> str | None:
    """The first row of the trace ``text`` (after its header) with another number of cells
    than ``cells``, in words, or None: a row cut short by a run killed as it wrote keeps
    the cells ``np.loadtxt`` reads when only others are lost (the state's name, the end of
    the last number). By commas where no cell is quoted (as a run writes it: ten times
    faster than the csv module), else as the csv module reads it."""
    if '"' not in text:
        for line, row in enumerate(text.split("\n")[1:], start=2):
            row = row.rstrip("\r")
            if row and row.count(",") + 1 != cells:
                return f"line {line} has {row.count(',') + 1} cells where the header has {cells}"
        return None
    try:
        for line, cut in enumerate(list(csv.reader(io.StringIO(text, newline="")))[1:],
                                   start=2):
            if cut and len(cut) != cells:
                return f"line {line} has {len(cut)} cells where the header has {cells}"
    except csv.Error as e:
        return f"not a trace as a run writes it ({e})"
    return None


def trace_numbers(text: str, columns: Sequence[str],
                  wanted: Sequence[str]) -> NDArray[np.float64]:
    """The numbers of the columns ``wanted`` (each one of ``columns``) of the trace.csv
    ``text``, whose header row must be ``columns`` (its ``trace.json``'s): an array of one
    row a tick (none for a trace of no tick) and a column each of ``wanted``. A
    :class:`DamagedTraceError` names what is wrong: no header row, a header of other
    columns (the first that differs), a row with other cells than the header's, a cell of
    a wanted column that is no number (each with its line: the header's is 1)."""
    try:
        header = next(csv.reader(io.StringIO(text, newline="")), [])
    except csv.Error as e:
        raise DamagedTraceError(f"not a trace as a run writes it ({e})") from None
    _check_header(header, columns)
    idx = [list(columns).index(c) for c in wanted]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "input contained no data": no rows, none read
            data = np.loadtxt(io.StringIO(text, newline=""), delimiter=",", skiprows=1,
                              usecols=idx, ndmin=2, dtype=np.float64)
    except ValueError:  # a cell that is no number, a row too short
        raise DamagedTraceError(_row_problem(text, columns, wanted)) from None
    if (ragged := _ragged_row(text, len(columns))) is not None:
        raise DamagedTraceError(ragged)
    return data.reshape(-1, len(wanted))


__all__ = ["MAX_TRACE_BYTES", "WHAT", "DamagedTraceError", "read_trace_text",
           "trace_numbers"]
