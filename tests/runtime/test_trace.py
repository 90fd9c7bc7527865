"""runtime.trace's reader of a paused run's trace (``run --from``): the rows of a trace it
wrote; None, never an exception, for a trace that is not there or of another task; and a
refusal that says why for a trace.json or trace.csv that is there but cannot be read."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import dsl.trace_csv
from runtime.trace import Trace, TraceLayout, UnreadableTraceError, read_rows
from tests.no_hang import within


def _saved(folder: Path) -> Trace:
    trace = Trace(TraceLayout(6, ("z",), (False,)), ("down", "up"))
    for k in range(3):
        row = trace.next_row()
        row[:] = k
        row[trace.slices["state"]] = k % 2
    trace.save(folder)
    return trace


def test_the_rows_of_a_saved_trace_read_back(tmp_path: Path) -> None:
    trace = _saved(tmp_path)
    rows = read_rows(tmp_path, trace.columns, trace.state_names)
    assert rows is not None and np.array_equal(rows, trace.table())
    assert read_rows(tmp_path, trace.columns, ("down",)) is None  # another task


@pytest.mark.parametrize(("damage", "problem"), [
    ("list", "not a trace's metadata: a list, not a JSON object"),
    ("folder", "a folder, not a trace's metadata"),
    ("not JSON", "not JSON (Expecting property name enclosed in double quotes: line 1 column 2 "
                 "(char 1))"),
    ("not UTF-8", "not UTF-8 text (byte 0xff at 0)"),
])
def test_a_trace_json_that_cannot_be_read_says_why(tmp_path: Path, damage: str,
                                                   problem: str) -> None:
    """A trace.json holding a JSON list was an AttributeError (list has no .get): run --from
    failed after the run, with a traceback; then it was None, and the resumed run was shown
    from the resume without a word. Now the refusal names the file and what is wrong with
    it (read_json_file's words), for run --from to say why."""
    trace = _saved(tmp_path)
    meta = tmp_path / "trace.json"
    meta.unlink()
    if damage == "list":
        meta.write_text("[1, 2]", encoding="utf-8")
    elif damage == "folder":
        meta.mkdir()
    elif damage == "not JSON":
        meta.write_text("{", encoding="utf-8")
    else:
        meta.write_bytes(b"\xff{}")
    with pytest.raises(UnreadableTraceError) as info:
        read_rows(tmp_path, trace.columns, trace.state_names)
    assert (info.value.path, info.value.problem) == (meta, problem)


def test_no_trace_json_is_none(tmp_path: Path) -> None:
    """A snapshot kept without its run's trace: nothing to show before the resume."""
    trace = _saved(tmp_path)
    (tmp_path / "trace.json").unlink()
    assert read_rows(tmp_path, trace.columns, trace.state_names) is None


@pytest.mark.parametrize(("damage", "problem"), [
    ("cut short", "line 4 has {cells} cells where the header has 41"),
    ("no number", "column state, line 3: 'x' is not a number"),
    ("empty", "empty: no header row (a run's trace starts with one naming its columns)"),
    ("not UTF-8", "not UTF-8 text (byte 0xff at 0)"),
    ("missing", "no such file, though trace.json is there (a run writes both)"),
    ("folder", "a folder, not a trace"),
    ("pipe", "not a regular file (a pipe or a device is never read)"),
    ("too large", "{size:,} bytes, more than the {limit:,} a trace may have"),
])
def test_a_trace_csv_that_cannot_be_read_says_why(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch,
                                                  damage: str, problem: str) -> None:
    """A trace.csv beside the snapshot that is no trace of this layout was None without a
    word (a last row cut short by a run killed as it wrote had been exit 3: a ragged table);
    a FIFO there blocked run --from for ever, and a file of any size was read. Now each is
    refused as every trace.csv is read (dsl.trace_csv: as a JSON file is), for run --from's
    note, as a trace.json that cannot be read is."""
    trace = _saved(tmp_path)
    csv_path = tmp_path / "trace.csv"
    data = csv_path.read_bytes()
    if damage == "cut short":
        csv_path.write_bytes(data[:-9])
        cells = len(data[:-9].split(b"\n")[3].split(b","))
        problem = problem.format(cells=cells)
    elif damage == "no number":
        lines = data.split(b"\n")
        lines[2] = b"0,x" + lines[2][lines[2].index(b",", 2):]
        csv_path.write_bytes(b"\n".join(lines))
    elif damage in ("empty", "not UTF-8"):
        csv_path.write_bytes(b"" if damage == "empty" else b"\xff" + data)
    elif damage in ("missing", "folder", "pipe"):
        csv_path.unlink()
        if damage == "folder":
            csv_path.mkdir()
        elif damage == "pipe":
            os.mkfifo(csv_path)
    else:
        monkeypatch.setattr(dsl.trace_csv, "MAX_TRACE_BYTES", len(data) - 1)
        problem = problem.format(size=len(data), limit=len(data) - 1)
    with within(10), pytest.raises(UnreadableTraceError) as info:
        read_rows(tmp_path, trace.columns, trace.state_names)
    assert (info.value.path, info.value.problem) == (csv_path, problem)
