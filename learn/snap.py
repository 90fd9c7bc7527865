"""Learn and evaluate the snap detector (docs/learning.md).

Training: the windows around each run's true snap (the simulator's ground-truth snap time
stands in for the paper's hand marking), offset removed, as draws of N(mu, Sigma); ``c`` from
the wanted detection probability (:mod:`learn.chi2`). Evaluation: the test value
``d2 = (x - mu)' Sigma^-1 (x - mu)`` of the window ending at every tick of the watched states.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from dsl.errors import SnapfitError
from dsl.name_suggestions import did_you_mean, listing
from dsl.sampling import periods_words, spacing_words, whole_periods
from learn.chi2 import threshold_for
from learn.errors import ModelError
from learn.provenance import Difference, LearnedOn, task_sha256
from learn.snap_model import (
    COV_KINDS,
    FloatArray,
    SnapModel,
    WindowLayout,
    default_offset_weights,
    remove_offset,
)
from learn.sweep_manifest import MANIFEST
from learn.traces import RunTrace, SweepRuns, load_sweep, read_sweep

DETECTION_SPAN_S = 0.05
"""A test crossing from the true snap to this long after it detects the snap [s]; any other
crossing (a separate run of ticks below the threshold) is a false alarm."""


def _step(run: RunTrace, layout: WindowLayout) -> int:
    """Ticks between two window samples (the trace's period from its first ticks).
    Raises ValueError when the spacing is no whole number of them (``check`` refuses such
    a model in a task; here it had been rounded and evaluated as another detector)."""
    dt = float(np.median(np.diff(run.time_s[:100]))) if len(run.time_s) > 1 else 1.0
    every = whole_periods(layout.spacing_s, dt)
    if every is None:
        raise ValueError(f"the model's samples are {spacing_words(layout.spacing_s)} apart, "
                         f"not {periods_words(dt)} in seed {run.seed}'s trace")
    return every


def window_at(run: RunTrace, layout: WindowLayout, end_tick: int) -> FloatArray | None:
    """The offset-free window vector whose newest sample is tick ``end_tick`` (None if the
    trace does not reach back far enough)."""
    step = _step(run, layout)
    first = end_tick - step * (layout.samples - 1)
    if first < 0 or end_tick >= run.channels.shape[1]:
        return None
    samples = run.channels[:, first:end_tick + 1:step]
    return remove_offset(samples, layout.weights()).reshape(-1)


def snap_window(run: RunTrace, layout: WindowLayout) -> FloatArray | None:
    """The training window: its sample ``snap_index`` at the true snap."""
    if run.snap_time_s is None:
        return None
    snap_tick = int(np.searchsorted(run.time_s, run.snap_time_s - 1e-9))
    step = _step(run, layout)
    return window_at(run, layout, snap_tick + step * (layout.samples - 1 - layout.snap_index))


def fit_covariance(windows: FloatArray, cov: str, band: int = 1) -> FloatArray:
    """Sigma of the rows of ``windows``: ``diag`` (variances only), ``band`` (neighbours within
    ``band`` samples of one channel), ``full``. A small floor keeps it invertible."""
    if cov not in COV_KINDS:
        raise ValueError(f"cov {cov!r} is none of {', '.join(COV_KINDS)}")
    full = np.atleast_2d(np.cov(windows, rowvar=False))
    n = full.shape[0]
    floor = 1e-6 * float(np.mean(np.diag(full))) + 1e-12
    if cov == "diag":
        sigma = np.diag(np.diag(full))
    elif cov == "band":
        i, j = np.indices((n, n))
        # A banded cut of a covariance need not be positive definite: shrink the
        # off-diagonal part until it is (the variances stay the measured ones).
        d = np.diag(np.diag(full))
        off = np.where(np.abs(i - j) <= band, full, 0.0) - d
        for alpha in np.linspace(1.0, 0.0, 21):
            sigma = d + alpha * off
            if float(np.linalg.eigvalsh(sigma)[0]) > floor:
                break
    else:
        sigma = full
    return np.asarray(sigma + floor * np.eye(n), dtype=float)


def fit(windows: FloatArray, layout: WindowLayout, cov: str, p: float,
        provenance: dict[str, Any]) -> SnapModel:
    """The model of these training windows (rows)."""
    if windows.shape[0] < 2:
        raise ValueError("at least two training snaps are needed")
    return SnapModel(layout=layout, mu=windows.mean(axis=0),
                     sigma=fit_covariance(windows, cov), cov=cov,
                     c=threshold_for(p, layout.n), p=p, provenance=provenance)


def fit_layout(layout: WindowLayout | None = None) -> WindowLayout:
    """The window a fit uses: ``layout`` (default :class:`WindowLayout`'s), with the default
    offset weights where it has none."""
    lay = layout or WindowLayout()
    if not lay.offset_weights:
        lay = WindowLayout(lay.channels, lay.samples, lay.spacing_s, lay.snap_index,
                           default_offset_weights(lay.samples, lay.snap_index))
    return lay


def learn_from_sweep(sweep_dir: Path, cov: str = "diag", p: float = 0.99,
                     layout: WindowLayout | None = None) -> SnapModel:
    """Fit a model on every run of ``sweep_dir`` whose truth has a snap."""
    lay = fit_layout(layout)
    return learn_from_runs(read_sweep(sweep_dir, lay.channels), cov, p, lay)


def learn_from_runs(sweep: SweepRuns, cov: str = "diag", p: float = 0.99,
                    layout: WindowLayout | None = None) -> SnapModel:
    """Fit a model on every run of the sweep read as ``sweep`` (:func:`learn.traces.read_sweep`,
    with ``layout``'s channels) whose truth has a snap."""
    lay = fit_layout(layout)
    picked = [(r.seed, w) for r in sweep.runs if (w := snap_window(r, lay)) is not None]
    if len(picked) < 2:
        raise ModelError(str(sweep.folder), f"{len(picked)} run(s) with a true snap; need 2")
    manifest = sweep.manifest
    provenance: dict[str, Any] = {
        "sweep": sweep.folder.name, "seeds": [s for s, _ in picked], "snaps": len(picked),
        "label": "simulator ground-truth snap_time_s", "task": manifest.task,
        "task_file": manifest.task_file, "task_sha256": manifest.source_sha256}
    read = _task_as_read(sweep)
    if read is not None:
        provenance["task_model_sha256"] = read
    return fit(np.array([w for _, w in picked]), lay, cov, p, provenance)


def _task_as_read(sweep: SweepRuns) -> str | None:
    """The sha256 of the sweep's task as read (:func:`learn.provenance.task_sha256`, with
    its ``--param`` overrides); None if its text no longer reads as a task (the model
    then records its text's sha256 alone)."""
    manifest = sweep.manifest
    try:
        task = manifest.task_text(sweep.folder / MANIFEST).load(dict(manifest.params))[0]
    except SnapfitError:
        return None
    return task_sha256(task)


def statistic(model: SnapModel, run: RunTrace, ticks: range) -> FloatArray:
    """``d2`` of the window ending at each tick (inf where no full window)."""
    lay = model.layout
    step = _step(run, lay)
    ends = np.arange(ticks.start, ticks.stop)
    out = np.full(len(ends), np.inf)
    ok = ends - step * (lay.samples - 1) >= 0
    if not ok.any():
        return out
    idx = ends[ok][:, None] + step * (np.arange(lay.samples) - (lay.samples - 1))[None, :]
    windows = run.channels[:, idx]  # channel, window, sample
    windows = windows - (windows @ lay.weights())[..., None]
    x = np.transpose(windows, (1, 0, 2)).reshape(len(idx), -1) - model.mu
    out[ok] = np.einsum("ij,jk,ik->i", x, model.sigma_inverse(), x)
    return out


def other_task_note(model: SnapModel, sweep: SweepRuns) -> str | None:
    """What differs between the task ``model`` was learned on (its provenance's ``task``,
    ``task_sha256`` and ``task_model_sha256``) and the one ``sweep`` ran, in words; None if
    nothing does (its twin in the other syntax, read as the same task, included), or the
    model does not say (older models)."""
    manifest = sweep.manifest
    learned = LearnedOn.of(model.provenance)
    if learned is None:
        return None
    how = learned.difference(manifest.task, manifest.source_sha256, _task_as_read(sweep))
    if how is Difference.OTHER_TASK:
        return (f"the model was learned on the task '{learned.task}', the sweep ran "
                f"'{manifest.task}': these figures measure it on another task's runs")
    if how is Difference.OTHER_TEXT:
        return (f"the model was learned on another text of the task '{manifest.task}' "
                f"(sha256 {str(learned.sha256)[:12]}, the sweep's "
                f"{manifest.source_sha256[:12]}): these figures measure it on the runs of an "
                "edited task")
    return None


@dataclass(frozen=True)
class RunEvaluation:
    seed: int
    time_s: FloatArray
    d2: FloatArray
    snap_time_s: float | None
    detected_at_s: float | None
    false_alarms: int


def evaluate_run(model: SnapModel, run: RunTrace, states: tuple[str, ...]) -> RunEvaluation:
    """The test over the ticks of the watched ``states``; the detection and false alarms."""
    watched = [i for i, s in enumerate(run.states) if s in states]
    mask = np.isin(run.state_index, watched)
    ticks = range(0) if not mask.any() else range(int(np.argmax(mask)),
                                                   int(len(mask) - np.argmax(mask[::-1])))
    d2 = statistic(model, run, ticks)
    t = run.time_s[ticks.start:ticks.stop]
    below = d2 < model.c * model.c
    starts = np.flatnonzero(below & ~np.concatenate(([False], below[:-1])))
    detected: float | None = None
    alarms = 0
    for s in starts:
        ts = float(t[s])
        snap = run.snap_time_s
        if snap is not None and detected is None and snap - 1e-9 <= ts <= snap + DETECTION_SPAN_S:
            detected = ts
        elif not (snap is not None and snap <= ts <= snap + DETECTION_SPAN_S):
            alarms += 1
    return RunEvaluation(run.seed, t, d2, run.snap_time_s, detected, alarms)


class UnknownStateError(ValueError):
    """A watched state that is no state of the sweep's task (the runs' ``trace.json``)."""


def task_states(runs: list[RunTrace]) -> tuple[str, ...]:
    """The states of the sweep's task, as its runs' traces name them (in their order)."""
    return tuple(dict.fromkeys(s for r in runs for s in r.states))


def unknown_states(states: tuple[str, ...], known: tuple[str, ...]) -> str | None:
    """``"unknown state 'sead' (did you mean 'seat'?); the task's states are ..."`` for the
    names of ``states`` that are none of ``known``, else None (a misspelt state was
    watched for no tick: a detection rate of 0)."""
    bad = [s for s in states if s not in known]
    if not bad:
        return None
    names = ", ".join(f"'{s}'{did_you_mean(s, known)}" for s in bad)
    return (f"unknown state{'s' if len(bad) > 1 else ''} {names}; the task's states are "
            f"{listing(known)}")


def evaluate(model: SnapModel, sweep: Path | SweepRuns,
             states: tuple[str, ...] = ("push", "seat", "lift")) -> tuple[dict[str, Any],
                                                                         list[RunEvaluation]]:
    """The figures of ``learn snap --evaluate`` and the per-run curves (for the plot), on the
    runs of the sweep folder ``sweep`` or of the sweep read as it (with the model's
    channels). Raises :class:`UnknownStateError` when a watched state is none of the
    task's."""
    runs = (sweep.runs if isinstance(sweep, SweepRuns)
            else load_sweep(sweep, model.layout.channels))
    problem = unknown_states(states, task_states(runs))
    if problem is not None:
        raise UnknownStateError(problem)
    evals = [evaluate_run(model, r, states) for r in runs]
    snaps = [e for e in evals if e.snap_time_s is not None]
    hits = [e for e in snaps if e.detected_at_s is not None]
    lat = [1000.0 * (float(e.detected_at_s) - float(e.snap_time_s)) for e in hits
           if e.detected_at_s is not None and e.snap_time_s is not None]
    watched_s = sum(float(e.time_s[-1] - e.time_s[0]) for e in evals if len(e.time_s) > 1)
    return {
        "runs": len(evals),
        "snaps": len(snaps),
        "detected": len(hits),
        "detection_rate": round(len(hits) / len(snaps), 4) if snaps else None,
        "false_alarms": sum(e.false_alarms for e in evals),
        "pushing_minutes": round(watched_s / 60.0, 3),
        "watched_ticks": sum(len(e.time_s) for e in evals),
        "watched_states": list(states),
        "latency_ms_median": round(float(np.median(lat)), 2) if lat else None,
        "latency_ms_max": round(float(np.max(lat)), 2) if lat else None,
        "c_squared": round(model.c * model.c, 4),
        "rows": [{"seed": e.seed, "snap_time_s": e.snap_time_s, "detected_at_s": e.detected_at_s,
                  "false_alarms": e.false_alarms} for e in evals],
    }, evals
