"""A sweep folder's runs as data: each run's summary, its trace columns and the true snap time.

Reads ``runs/<seed>/summary.json``, ``trace.json`` (the column names) and ``trace.csv`` (the
numbers) that ``assembly-run sweep --traces`` writes; never the simulator.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from dsl.json_files import JsonFileError, read_json
from learn.errors import ModelError
from learn.run_summary import summary_problem

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class RunTrace:
    """One run: ``time_s`` [s], the asked ``channels`` (rows: channel, columns: tick), the
    state name per tick, and ``snap_time_s``: the simulator's ground-truth snap (None if none)."""

    seed: int
    time_s: FloatArray
    channels: FloatArray
    states: tuple[str, ...]
    state_index: NDArray[np.int64]
    snap_time_s: float | None


def load_run(run_dir: Path, channels: tuple[str, ...]) -> RunTrace:
    """Read one ``runs/<seed>`` folder."""
    try:
        summary = read_json(run_dir / "summary.json")
        meta = read_json(run_dir / "trace.json")
    except OSError as e:
        raise ModelError(str(run_dir), f"no trace here ({e.strerror}); sweep with --traces") from e
    except JsonFileError as e:
        raise ModelError(str(run_dir), f"a summary or trace.json: {e}") from e
    if (problem := summary_problem(summary, verdict=False)) is not None:
        raise ModelError(str(run_dir / "summary.json"), problem)
    if not isinstance(meta, dict):
        raise ModelError(str(run_dir / "trace.json"), "not a trace's JSON object")
    columns: list[str] = list(meta.get("columns", []))
    wanted = ("time_s", "state", *channels)
    missing = [c for c in wanted if c not in columns]
    if missing:
        raise ModelError(str(run_dir / "trace.json"), f"no column {', '.join(missing)}")
    idx = [columns.index(c) for c in wanted]
    try:
        data = np.loadtxt(run_dir / "trace.csv", delimiter=",", skiprows=1, usecols=idx,
                          ndmin=2)
    except (OSError, ValueError) as e:  # a cell that is no number, bytes that are not text
        raise ModelError(str(run_dir / "trace.csv"), f"not a trace as a sweep writes it "
                         f"({e})") from None
    snap = summary.get("sim_truth", {}).get("snap_time_s")
    return RunTrace(seed=int(summary.get("seed", run_dir.name)), time_s=data[:, 0],
                    channels=data[:, 2:].T.copy(), states=tuple(meta.get("states", [])),
                    state_index=data[:, 1].astype(np.int64),
                    snap_time_s=None if snap is None else float(snap))


def load_sweep(sweep_dir: Path, channels: tuple[str, ...]) -> list[RunTrace]:
    """Every run of a sweep folder that has a trace, by seed."""
    runs = sweep_dir / "runs"
    if not runs.is_dir():
        raise ModelError(str(sweep_dir), "not a sweep folder (no runs/)")
    dirs = sorted((d for d in runs.iterdir() if (d / "trace.csv").is_file()),
                  key=lambda d: (len(d.name), d.name))
    if not dirs:
        raise ModelError(str(sweep_dir), "no run has a trace; sweep with --traces")
    return [load_run(d, channels) for d in dirs]
