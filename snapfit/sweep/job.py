"""One seed of a sweep, as a worker runs it: on a local process or a Dask worker alike.

A :class:`SweepJob` carries the task's text (not a path to re-read), so every worker runs
the same task even if the file changes during the sweep, and a worker on another machine
needs no copy of it. ``--vary`` overrides travel as their text and are applied on the
worker with the same parser; the result is the run's ``summary.json`` as a dict (plain JSON
data). Each episode depends on its seed alone, so a seed gives the same summary wherever
it runs (apart from the timing fields in :data:`TIMING_FIELDS`).
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import dsl
from dsl.load import load_with_warnings, syntax_of
from runtime.run_options import RunOptions
from snapfit.model_files import check_model_files
from snapfit.runner import compile_for_scene, run_episode
from snapfit.sweep.vary import apply_vary, vary_of
from solver.compile import CompiledTask

TIMING_FIELDS = ("realtime_factor", "wall_s")
"""Fields of a run's summary that measure the machine, not the run."""


@dataclass(frozen=True)
class SweepJob:
    """What every seed of one sweep shares.

    ``source``: the task file's text; ``file``: its path as given (positions in messages,
    relative robot files); ``vary``: ``(name, range text)`` overrides; ``params``:
    ``(name, value text)`` parameter overrides (``--param``); ``trace_dir``: the
    sweep's ``runs/`` folder when traces are kept (``--traces``), else None. Traces are
    written by the worker, so with remote workers that folder must be on a shared disk.
    """

    source: str
    file: str
    vary: tuple[tuple[str, str], ...] = ()
    trace_dir: str | None = None
    params: tuple[tuple[str, str], ...] = ()
    misclassify: float = 0.0
    """A tree's label-swap probability (``--misclassify``, ``runtime.tree``)."""
    replan: bool = True
    """Whether a tree re-plans online (``--no-replan`` turns it off)."""

    def task(self) -> dsl.Task:
        """The task as the sweep runs it: parsed, with the overrides applied."""
        task = load_with_warnings(self.source, self.file, syntax_of(self.file),
                                  dict(self.params))[0]
        return apply_vary(task, vary_of(self.vary, task))


@functools.lru_cache(maxsize=4)
def compiled_task(job: SweepJob) -> CompiledTask:
    """The task compiled once per worker process, not once per seed."""
    return compile_for_scene(job.task())


def checked_compile(job: SweepJob) -> CompiledTask:
    """What a sweep checks of its job before a folder is made or a seed runs again, in
    ``run``'s order: the compile, then every model file the task names (snap models,
    approach profiles, the tree's observation model:
    :func:`snapfit.model_files.check_model_files`, ``run``'s readers and messages). A
    worker reads the models only as its first episode sets up, so a missing one was found
    after the folder was made and the progress bar had started."""
    compiled = compiled_task(job)
    check_model_files(job.task())
    return compiled


def run_seed(job: SweepJob, seed: int) -> dict[str, Any]:
    """Run one seeded episode; return its summary (``summary.json``'s content)."""
    t0 = time.perf_counter()
    report = run_episode(compiled_task(job), seed, RunOptions(), misclassify=job.misclassify,
                         replan=job.replan)
    summary = report.summary()
    if job.trace_dir is not None:
        folder = Path(job.trace_dir) / str(seed)
        folder.mkdir(parents=True, exist_ok=True)
        report.result.trace.meta.update({"task": report.task.task, "source": job.file,
                                         "seed": seed})
        report.result.trace.save(folder)
    summary["wall_s"] = round(time.perf_counter() - t0, 3)
    return summary
