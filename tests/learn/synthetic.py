"""Synthetic traces in the sweep layout: a flat Fz/Mpsi with noise and, optionally, a dip."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from learn.sweep_manifest import MANIFEST, Manifest
from learn.traces import RunTrace

PERIOD_S = 0.001
STATES = ("push", "done")


def dip(t_rel_s: np.ndarray, depth: float) -> np.ndarray:
    """A snap shape: a sharp drop at t_rel = 0 that recovers over 20 ms, a step up before."""
    shape = np.where(t_rel_s < 0, 0.0, -depth * np.exp(-t_rel_s / 0.01))
    return np.where((t_rel_s > -0.02) & (t_rel_s < 0), 0.3 * depth, shape)


def synthetic_run(seed: int, snap_time_s: float | None, n: int = 1200,
                  noise: float = 0.02) -> RunTrace:
    rng = np.random.default_rng(seed)
    t = np.arange(n) * PERIOD_S
    fz = 20.0 + noise * rng.standard_normal(n)
    mpsi = 0.1 + 0.001 * rng.standard_normal(n)
    if snap_time_s is not None:
        fz += dip(t - snap_time_s, 3.0)
        mpsi += dip(t - snap_time_s, 0.02)
    return RunTrace(seed=seed, time_s=t, channels=np.vstack([fz, mpsi]), states=STATES,
                    state_index=np.zeros(n, dtype=np.int64), snap_time_s=snap_time_s)


TASK = "synthetic"
TASK_SOURCE = "task synthetic\n"
"""The name and text of the task the synthetic sweep folder's manifest says it ran."""


def write_manifest(folder: Path, task: str = TASK, source: str = TASK_SOURCE) -> None:
    """The folder's ``sweep.json`` (a sweep writes it first): only what learn reads of it."""
    folder.mkdir(parents=True, exist_ok=True)
    manifest = Manifest(task=task, file=f"{task}.task", source=source, seeds=(), vary=(),
                        traces=True)
    (folder / MANIFEST).write_text(json.dumps(manifest.to_json()))


def write_run(folder: Path, run: RunTrace) -> None:
    """``runs/<seed>/`` as ``sweep --traces`` writes it (only the columns learn reads), and
    the folder's ``sweep.json`` if it has none yet."""
    if not (folder / MANIFEST).exists():
        write_manifest(folder)
    d = folder / "runs" / str(run.seed)
    d.mkdir(parents=True)
    cols = ["time_s", "state", "f_Fx", "f_Fz", "f_Mpsi"]
    (d / "trace.json").write_text(json.dumps({"columns": cols, "states": list(run.states)}))
    data = np.column_stack([run.time_s, run.state_index, np.zeros_like(run.time_s),
                            run.channels[0], run.channels[1]])
    np.savetxt(d / "trace.csv", data, delimiter=",", header=",".join(cols), comments="")
    (d / "summary.json").write_text(json.dumps(
        {"seed": run.seed, "sim_truth": {"snap_time_s": run.snap_time_s}}))
