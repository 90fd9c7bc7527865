"""runtime.trace's reader of a paused run's trace (``run --from``): the rows of a trace it
wrote; None, never an exception, for a trace that is not there or of another task; and a
refusal that says why for a trace.json that is there but cannot be read."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from runtime.trace import Trace, TraceLayout, UnreadableTraceError, read_rows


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


def test_a_trace_csv_cut_short_is_none(tmp_path: Path) -> None:
    """A last row cut short (a run killed as it wrote) made a ragged table whose reshape
    raised outside the reader's guard: run --from ended on an internal error, exit 3."""
    trace = _saved(tmp_path)
    csv_path = tmp_path / "trace.csv"
    csv_path.write_bytes(csv_path.read_bytes()[:-9])
    assert read_rows(tmp_path, trace.columns, trace.state_names) is None
