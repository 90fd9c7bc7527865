"""dsl.trace_csv: the one parser of a trace.csv, for learn's sweeps and run --from alike.

There were two (``learn.traces``: np.loadtxt of the columns it wanted; ``runtime.trace``:
the csv module, row by row), which refused other damage in other words: run --from read
a trace.csv whose header named other columns than its trace.json under trace.json's
names, and learn read a row cut short (or grown) wherever the cells it wanted were still
there. Now one parser refuses both, in one wording, for both readers.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from dsl.trace_csv import DamagedTraceError, trace_numbers
from learn import ModelError
from learn.traces import load_run
from runtime.trace import Trace, TraceLayout, UnreadableTraceError, read_rows

COLUMNS = ["time_s", "state", "f_Fz", "state_name"]
ROWS = "0,0,1.5,push\r\n0.001,0,1.25,push\r\n"


def _text(header: str = "time_s,state,f_Fz,state_name", rows: str = ROWS) -> str:
    return header + "\r\n" + rows


def test_the_wanted_columns_are_read_as_numbers() -> None:
    data = trace_numbers(_text(), COLUMNS, ["time_s", "f_Fz"])
    assert np.array_equal(data, [[0.0, 1.5], [0.001, 1.25]])
    assert trace_numbers(_text(rows=""), COLUMNS, ["f_Fz"]).shape == (0, 1)


@pytest.mark.parametrize(("text", "problem"), [
    (_text("time_s,stat,f_Fz,state_name"), "column 2 of the header row is 'stat' where "
     "trace.json's columns have 'state': the two files are not of one trace"),
    ("", "empty: no header row (a run's trace starts with one naming its columns)"),
    (_text(rows="0,0,1.5\r\n"), "line 2 has 3 cells where the header has 4"),  # name lost
    (_text(rows=ROWS + "0.002,0,1.0,push,7\r\n"), "line 4 has 5 cells where the header has 4"),
    (_text(rows="0,0,x,push\r\n"), "column f_Fz, line 2: 'x' is not a number"),
    # Cells float() takes but np.loadtxt does not: named by their line too (they fell
    # through to the generic "not a trace as a run writes it").
    (_text(rows='0,0,"1",push\r\n'), "column f_Fz, line 2: '\"1\"' is not a number"),
    (_text(rows="0,0,1_0,push\r\n"), "column f_Fz, line 2: '1_0' is not a number"),
])
def test_each_defect_is_named_by_its_line_and_column(text: str, problem: str) -> None:
    with pytest.raises(DamagedTraceError) as info:
        trace_numbers(text, COLUMNS, ["time_s", "state", "f_Fz"])
    assert str(info.value) == problem


def _run_folder(folder: Path) -> tuple[Trace, Path]:
    """A run's trace as runtime.trace saves it, with a summary (as a sweep's run has)."""
    trace = Trace(TraceLayout(6, ("z",), (False,)), ("down", "up"))
    for k in range(3):
        trace.next_row()[:] = k % 2
    trace.save(folder)
    (folder / "summary.json").write_text(json.dumps({"seed": 0, "sim_truth": {
        "snap_time_s": None}}))
    return trace, folder / "trace.csv"


def test_learn_and_run_from_refuse_one_damage_in_one_wording(tmp_path: Path) -> None:
    """A header row renamed and a row that lost its state's name: both readers refuse
    them, with the same words (run --from read the first under trace.json's names)."""
    trace, csv_path = _run_folder(tmp_path)
    text = csv_path.read_text(encoding="utf-8")
    for damaged, problem in (
            (text.replace("f_Fz", "f_Fq", 1), f"column {trace.columns.index('f_Fz') + 1} of "
             "the header row is 'f_Fq' where trace.json's columns have 'f_Fz': the two files "
             "are not of one trace"),
            (text.rstrip().rsplit(",", 1)[0] + "\r\n", "line 4 has 40 cells where the "
             "header has 41")):
        csv_path.write_text(damaged, encoding="utf-8")
        with pytest.raises(UnreadableTraceError) as run_from:
            read_rows(tmp_path, trace.columns, trace.state_names)
        with pytest.raises(ModelError) as learn:
            load_run(tmp_path, ("f_Fz",))
        assert run_from.value.problem == learn.value.reason == problem
