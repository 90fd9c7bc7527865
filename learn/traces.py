"""A sweep folder's runs as data: each run's summary, its trace columns and the true snap time.

Reads ``runs/<seed>/summary.json``, ``trace.json`` (the column names) and ``trace.csv`` (the
numbers) that ``assembly-run sweep --traces`` writes; never the simulator. Every refusal is
a :class:`ModelError` naming the one file at fault (and its key, or its column and line);
a trace.csv is read as every one is (:mod:`dsl.trace_csv`: a pipe refused, never waited
on, nothing over its size limit).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dsl.bounded_files import RefusedFileError
from dsl.json_files import JsonFileError, read_json_file
from dsl.trace_csv import read_trace_text, trace_numbers
from learn.errors import ModelError
from learn.run_summary import summary_problem
from learn.sweep_manifest import Manifest, read_manifest, resume_command

FloatArray = NDArray[np.float64]

RUN_FILES = ("summary.json", "trace.json", "trace.csv")
"""The files of one run folder of a sweep made with ``--traces``."""


@dataclass(frozen=True)
class RunTrace:
    """One run: ``time_s`` [s], the asked ``channels`` (rows: channel, columns: tick), the
    state name per tick, ``snap_time_s``: the simulator's ground-truth snap (None if none),
    and the summary it came with."""

    seed: int
    time_s: FloatArray
    channels: FloatArray
    states: tuple[str, ...]
    state_index: NDArray[np.int64]
    snap_time_s: float | None
    summary: dict[str, Any] = field(default_factory=dict)
    """The run's ``summary.json`` as read (checked by :func:`learn.run_summary.summary_problem`)."""


def _short(value: Any) -> str:
    """``value`` as the message quotes it: its repr, cut at 80 characters."""
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _read(path: Path, what: str, missing: str = "no such file") -> Any:
    """The JSON of one run file, or a ModelError naming it: ``missing`` (the words for a
    file that is not there), a folder, unreadable, not JSON. ``what`` says what the file
    should be (in the message of a folder)."""
    try:
        return read_json_file(path, what, missing)
    except JsonFileError as e:
        raise ModelError(path, str(e)) from None


def _summary(run_dir: Path) -> tuple[int, float | None, dict[str, Any]]:
    """The seed, the true snap time [s] (None: no snap) and the whole of
    ``run_dir/summary.json``."""
    path = run_dir / "summary.json"
    if not path.exists() and not path.is_symlink():
        raise ModelError(path, "no such file: the run has a trace but no summary, so it did "
                         "not finish; finish the sweep with "
                         f"'{resume_command(run_dir.parent.parent)}'")
    summary = _read(path, "a run summary")
    if (problem := summary_problem(summary, verdict=False)) is not None:
        raise ModelError(path, problem)
    snap = summary.get("sim_truth", {}).get("snap_time_s")  # checked by summary_problem
    return int(summary["seed"]), None if snap is None else float(snap), summary


def _names(meta: dict[str, Any], key: str, path: Path) -> list[str]:
    """``meta[key]``: a list of names (trace.json's ``columns`` or ``states``)."""
    value = meta.get(key)
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise ModelError(path, f"{key}: not a list of names (got {_short(value)})")
    return value


def _numbers(path: Path, columns: list[str], wanted: tuple[str, ...]) -> FloatArray:
    """The ``wanted`` columns of the trace.csv ``path``, read and parsed as every trace.csv is
    (:mod:`dsl.trace_csv`: a regular file within its size limit, UTF-8, its header row
    trace.json's ``columns``), or a ModelError naming it."""
    try:
        text = read_trace_text(path, "no such file, though trace.json is there; a sweep "
                               "with --traces writes both")
        return trace_numbers(text, columns, wanted)
    except RefusedFileError as e:
        raise ModelError(path, str(e)) from None


def _check_column(path: Path, name: str, values: FloatArray, states: int) -> None:
    """Refuse a column whose numbers no sweep writes: not finite, a state that is no index
    into trace.json's states, a time that goes back. Lines are the file's (header: 1)."""
    bad = ~np.isfinite(values)
    if name == "state":
        bad |= (values != np.round(values)) | (values < 0) | (values >= states)
    elif name == "time_s":
        bad[1:] |= np.diff(values) < 0
    if not bad.any():
        return
    row = int(np.argmax(bad))
    what = (f"not the index of one of the {states} states trace.json lists (0 to "
            f"{states - 1})" if name == "state" and math.isfinite(values[row])
            else "earlier than the line before" if name == "time_s" and
            math.isfinite(values[row]) else "not a finite number")
    raise ModelError(path, f"column {name}, line {row + 2}: {values[row]:g} is {what}")


def load_run(run_dir: Path, channels: tuple[str, ...]) -> RunTrace:
    """Read one ``runs/<seed>`` folder: the ``time_s``, ``state`` and ``channels`` columns."""
    seed, snap, summary = _summary(run_dir)
    meta_path, csv_path = run_dir / "trace.json", run_dir / "trace.csv"
    if not meta_path.exists() and not csv_path.exists():
        raise ModelError(csv_path, "no such file (nor trace.json): this run has a summary but "
                         "no trace, though other runs of the sweep have one; move its folder "
                         "out of runs/ to leave it out, or sweep again with --traces")
    meta = _read(meta_path, "a trace's JSON object", "no such file, though trace.csv is "
                 "there; a sweep with --traces writes both")
    if not isinstance(meta, dict):
        raise ModelError(meta_path, f"not a trace's JSON object: a {type(meta).__name__}")
    columns = _names(meta, "columns", meta_path)
    states = _names(meta, "states", meta_path)
    wanted = ("time_s", "state", *channels)
    if missing := [c for c in wanted if c not in columns]:
        raise ModelError(meta_path, f"columns: no {', '.join(missing)} (a sweep's trace "
                         f"has them; this one has {', '.join(columns[:12]) or 'none'}"
                         f"{', ...' if len(columns) > 12 else ''})")
    data = _numbers(csv_path, columns, wanted)
    if data.shape[0] == 0:
        raise ModelError(csv_path, "no rows under the header (a sweep's trace has one a tick)")
    for j, name in enumerate(wanted):
        _check_column(csv_path, name, data[:, j], len(states))
    return RunTrace(seed=seed, time_s=data[:, 0], channels=data[:, 2:].T.copy(),
                    states=tuple(states), state_index=data[:, 1].astype(np.int64),
                    snap_time_s=snap, summary=summary)


def _is_run(folder: Path) -> bool:
    """Whether ``folder`` holds any file of a run (a folder made by a run that was
    stopped before it wrote one is skipped)."""
    return any((folder / name).exists() or (folder / name).is_symlink() for name in RUN_FILES)


def _run_dirs(sweep_dir: Path) -> list[Path]:
    """The run folders of a sweep folder, by seed."""
    runs = sweep_dir / "runs"
    if not runs.is_dir():
        raise ModelError(str(sweep_dir), "not a sweep folder (no runs/)")
    return sorted((d for d in runs.iterdir() if d.is_dir() and _is_run(d)),
                  key=lambda d: (len(d.name), d.name))


def _load_runs(sweep_dir: Path, dirs: list[Path], channels: tuple[str, ...]) -> list[RunTrace]:
    """The runs of the run folders ``dirs`` of ``sweep_dir``; each must have its trace."""
    if not any((d / "trace.json").exists() or (d / "trace.csv").exists() for d in dirs):
        raise ModelError(str(sweep_dir), "no run has a trace; sweep with --traces")
    return [load_run(d, channels) for d in dirs]


def load_sweep(sweep_dir: Path, channels: tuple[str, ...]) -> list[RunTrace]:
    """Every run of a sweep folder, by seed; each must have its trace."""
    return _load_runs(sweep_dir, _run_dirs(sweep_dir), channels)


@dataclass(frozen=True)
class SweepRuns:
    """A sweep folder as ``learn snap`` reads it, once: its ``sweep.json`` (what the sweep
    ran: the task a model is learned on or measured on), its runs by seed, and the seeds
    the manifest asks for that have no run under ``runs/`` (a sweep stopped before them,
    or their folders moved out: learned from, or measured on, the runs there are)."""

    folder: Path
    manifest: Manifest
    runs: list[RunTrace]
    unrun: tuple[int, ...]
    asked: int
    """How many seeds the manifest asks for."""


def read_sweep(sweep_dir: Path, channels: tuple[str, ...]) -> SweepRuns:
    """The runs of ``sweep_dir`` (the ``channels`` of their traces, as :func:`load_sweep`
    reads them), then its manifest (:func:`learn.sweep_manifest.read_manifest`): ``runs/``
    listed once and ``sweep.json`` read once, for the model's provenance, the note on
    another task and the note on the seeds with no run alike."""
    dirs = _run_dirs(sweep_dir)
    runs = _load_runs(sweep_dir, dirs, channels)
    manifest = read_manifest(sweep_dir)
    stored = {d.name for d in dirs}
    unrun = tuple(s for s in dict.fromkeys(manifest.seeds) if str(s) not in stored)
    return SweepRuns(sweep_dir, manifest, runs, unrun, len(set(manifest.seeds)))
