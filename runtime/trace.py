"""The trace of a run: every tick's time, state, joints, flange pose, wrench, outputs, command.

Rows go into preallocated blocks (one slice write per group and tick, no growth per tick).
``save`` writes ``trace.csv`` (one header row, a ``time_s`` column first: pandas and
PlotJuggler open it as is) and ``trace.json`` (metadata: column units, state names, the
run's seed and task, so the file is self-describing and machine-readable).
"""

from __future__ import annotations

import csv
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from dsl.bounded_files import RefusedFileError
from dsl.json_files import JsonFileError, read_json_file
from dsl.trace_csv import read_trace_text, trace_numbers

_BLOCK_ROWS = 8192


@dataclass
class TraceLayout:
    """Column groups and their widths, in order."""

    n_joints: int
    output_names: tuple[str, ...]
    output_is_angle: tuple[bool, ...]
    estimator_names: tuple[str, ...] = ()
    stored_names: tuple[str, ...] = ()

    def groups(self) -> list[tuple[str, list[str], str]]:
        """(group, column names, unit) in column order."""
        outs = list(self.output_names)
        fy_names = [("M" if a else "F") + o for o, a in zip(outs, self.output_is_angle,
                                                            strict=True)]
        wrench = ["fx", "fy", "fz", "mx", "my", "mz"]
        groups = [
            ("time", ["time_s"], "s"),
            ("state", ["state"], "index"),
            ("q", [f"q{i}_rad" for i in range(self.n_joints)], "rad"),
            ("p", ["flange_x_m", "flange_y_m", "flange_z_m"], "m"),
            ("r", [f"flange_r{i}{j}" for i in range(3) for j in range(3)], "1"),
            ("wrench", [f"wrench_{c}" for c in wrench], "N, N m"),
            ("wrench_raw", [f"wrench_raw_{c}" for c in wrench], "N, N m"),
            ("y", [f"y_{o}" for o in outs], "m or rad"),
            ("f_y", [f"f_{n}" for n in fy_names], "N or N m"),
            ("qdot", [f"qdot{i}_rad_s" for i in range(self.n_joints)], "rad/s"),
        ]
        if self.estimator_names:
            # Each estimator's estimate and its std (runtime.estimator), after the tick.
            groups.append(("estimates", [f"est_{n}{c}" for n in self.estimator_names
                                         for c in ("_m", "_std_m")], "m"))
        if self.stored_names:
            # Stored values (runtime.stores), SI, NaN until first kept.
            groups.append(("stored", [f"stored_{n}" for n in self.stored_names], "SI"))
        return groups


class Trace:
    """A growing table of per-tick rows, and the state names the ``state`` column indexes."""

    def __init__(self, layout: TraceLayout, state_names: tuple[str, ...]) -> None:
        self.layout = layout
        self.state_names = state_names
        self.columns: list[str] = []
        self.slices: dict[str, slice] = {}
        col = 0
        for group, names, _ in layout.groups():
            self.slices[group] = slice(col, col + len(names))
            self.columns.extend(names)
            col += len(names)
        self.width = col
        self._blocks: list[np.ndarray] = [np.zeros((_BLOCK_ROWS, col))]
        self._row = 0
        self._before = np.zeros((0, col))  # rows of the run this one resumed (prepend_rows)
        self.meta: dict[str, Any] = {}

    def next_row(self) -> np.ndarray:
        """The row to fill for this tick (a view into the current block)."""
        if self._row == _BLOCK_ROWS:
            self._blocks.append(np.zeros((_BLOCK_ROWS, self.width)))
            self._row = 0
        row = self._blocks[-1][self._row]
        self._row += 1
        return row

    @property
    def n_rows(self) -> int:
        """Rows this run recorded (the rows of a run it resumed not counted)."""
        return (len(self._blocks) - 1) * _BLOCK_ROWS + self._row

    def recent(self, k: int) -> np.ndarray | None:
        """The last ``k`` rows (a view), or None where they span two blocks (never when
        ``k`` divides the block's rows and ``n_rows`` is a multiple of ``k``)."""
        if k > self._row:
            return None
        return self._blocks[-1][self._row - k: self._row]

    def prepend_rows(self, rows: np.ndarray) -> None:
        """Put the rows of the run this one resumed (``run --from``) before its own, so the
        saved trace and the plot show the whole run. ``rows``: (n, width), this layout."""
        if rows.ndim != 2 or rows.shape[1] != self.width:
            raise ValueError(f"rows of width {rows.shape[-1]}, this trace has {self.width}")
        t = self.slices["time"].start
        if self.n_rows:  # the paused run's last tick is the resumed run's first: keep one
            rows = rows[rows[:, t] < self._blocks[0][0, t] - 1e-6]  # 1 us: float noise
        self._before = np.array(rows, dtype=float)
        self.meta["rows_before_resume"] = int(rows.shape[0])

    def table(self) -> np.ndarray:
        """All rows as one (rows before a resume + n_rows, width) array."""
        full = [self._before, *self._blocks[:-1], self._blocks[-1][: self._row]]
        return np.concatenate(full, axis=0)

    def column(self, name: str) -> np.ndarray:
        return self.table()[:, self.columns.index(name)]

    def group(self, name: str) -> np.ndarray:
        return self.table()[:, self.slices[name]]

    def save(self, folder: Path) -> tuple[Path, Path]:
        """Write ``trace.csv`` and ``trace.json`` into ``folder`` (which must exist)."""
        csv_path = folder / "trace.csv"
        meta_path = folder / "trace.json"
        table = self.table()
        with csv_path.open("w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow([*self.columns, "state_name"])
            state_col = self.slices["state"].start
            for row in table:
                w.writerow([f"{v:.9g}" for v in row] + [self.state_names[int(row[state_col])]])
        meta = {
            "format": "snapfit-trace",
            "version": 1,
            "rows": int(table.shape[0]),
            "columns": [*self.columns, "state_name"],
            "groups": {g: {"columns": n, "unit": u} for g, n, u in self.layout.groups()},
            "states": list(self.state_names),
            "conventions": {
                "wrench": "environment on tool, world axes, moment about the flange origin",
                "flange_r": "rotation matrix of the flange in world, row-major",
                "estimates": "est_NAME_m: estimator NAME's estimate of its uncertainty "
                             "coordinate [m], est_NAME_std_m: its standard deviation [m]; the "
                             "value the chain used in that tick",
                "stored": "stored_NAME: the stored value NAME (store NAME = ...), SI; NaN "
                          "until the task first keeps it",
            },
            **self.meta,
        }
        meta_path.write_text(json.dumps(meta, indent=2) + "\n", encoding="utf-8")
        return csv_path, meta_path


@dataclass(frozen=True)
class StateVisit:
    """One stay in a state: when it began and ended [s], and what ended it.

    ``element``: the task element the state ran (``dsl.elements``), and ``element_end``
    what ended it: ``step`` (its step size passed), ``threshold`` (a stop threshold
    passed) or ``other`` (the state's own exit: a timeout, a guard, its own transition);
    both None for a state that runs no element (and then absent from the JSON)."""

    name: str
    t_start_s: float
    t_end_s: float
    exit: str
    readings: tuple[tuple[Any, float], ...] = field(default=(), compare=False)
    """What tripped the exit: each compared quantity (an expression) and its value [SI]
    when the condition fired; empty for a timeout or a resumed visit."""
    element: str | None = None
    element_end: str | None = None

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"name": self.name, "t_start_s": round(self.t_start_s, 6),
                               "t_end_s": round(self.t_end_s, 6), "exit": self.exit}
        if self.element is not None:
            out["element"] = self.element
            out["element_end"] = self.element_end
        return out


@dataclass(frozen=True)
class SafetyStop:
    """Why a run stopped the robot: a safety limit was passed (a record, never raised).

    ``limit`` names the limit and so the signal that passed it (``max_force`` and
    ``max_torque``: the filtered wrench; ``max_raw_force`` and ``max_raw_torque``: the
    unfiltered, per-tick wrench; ``euler_singularity``, ``diverged``), ``measured`` and
    ``threshold`` are the values in ``unit``; ``state`` is the state the run was in and
    ``time_s`` [s] the robot time of the stop. ``detail``: what was seen, where the limit's
    name does not say it all (``chatter``: which joint, how).
    """

    limit: str
    measured: float
    threshold: float
    unit: str
    state: str
    time_s: float
    detail: str = ""

    def __str__(self) -> str:
        return (f"safety stop in state '{self.state}' at t = {self.time_s:.3f} s: {self.limit} "
                f"(measured {self.measured:.4g} {self.unit}, limit {self.threshold:.4g} "
                f"{self.unit})" + (f": {self.detail}" if self.detail else ""))

    def to_json(self) -> dict[str, Any]:
        out = {"limit": self.limit, "measured": self.measured, "threshold": self.threshold,
               "unit": self.unit, "state": self.state, "time_s": self.time_s}
        if self.detail:
            out["detail"] = self.detail
        return out


class UnreadableTraceError(ValueError):
    """:func:`read_rows`'s refusal of a ``trace.json`` or ``trace.csv`` that is there but
    cannot be read (a folder, a pipe, too large, not JSON, no JSON object, a row cut short):
    ``path``, and ``problem``, what is wrong with it in words (a refusal of the file itself
    in :mod:`dsl.bounded_files`'s words, as every file snapfit is given is refused)."""

    def __init__(self, path: Path, problem: str) -> None:
        super().__init__(f"{path}: {problem}")
        self.path = path
        self.problem = problem


def read_rows(folder: Path, columns: list[str], state_names: tuple[str, ...]) -> np.ndarray | None:
    """The numeric rows of the ``trace.csv`` in ``folder`` if it was written with exactly
    ``columns`` and ``state_names`` (the same task); None otherwise (no trace.json, another
    layout: a resumed run is then shown from where it resumed). A trace.json or trace.csv
    that is there but cannot be read (the trace.csv as every one is read and parsed,
    :mod:`dsl.trace_csv`: a pipe refused, never waited on, nothing over its size limit, a
    header of other columns, a row cut short, a cell that is no number) is an
    :class:`UnreadableTraceError`, so that the caller can say why the run is shown so."""
    meta_path, csv_path = folder / "trace.json", folder / "trace.csv"
    if not os.path.lexists(meta_path):
        return None
    try:
        meta = read_json_file(meta_path, "a trace's metadata")
    except JsonFileError as e:
        raise UnreadableTraceError(meta_path, str(e)) from None
    if not isinstance(meta, dict):
        raise UnreadableTraceError(meta_path, f"not a trace's metadata: a "
                                   f"{type(meta).__name__}, not a JSON object")
    if meta.get("columns") != [*columns, "state_name"] or meta.get("states") != list(state_names):
        return None
    try:  # read and parsed as every trace.csv is (learn's sweeps too): dsl.trace_csv
        text = read_trace_text(csv_path, "no such file, though trace.json is there (a run "
                                         "writes both)")
        return trace_numbers(text, [*columns, "state_name"], columns)
    except RefusedFileError as e:
        raise UnreadableTraceError(csv_path, str(e)) from None
