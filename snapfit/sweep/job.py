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
import shutil
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import dsl
from dsl.load import load_with_warnings, syntax_of
from runtime.run_options import RunOptions
from snapfit.model_files import check_model_files
from snapfit.runner import compile_for_scene, run_episode
from snapfit.sweep.folder import new_unstored_dir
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
    written by the worker (into a folder of their own until the run is stored,
    :func:`run_seed`), so with remote workers that folder must be on a shared disk.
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


UNSTORED_TRACES = "unstored_traces"
"""The key of :func:`run_seed`'s result that names the folder holding the run's trace files
(``--traces``) until the sweep stores the run (:func:`stored_parts`): never in a stored
summary."""


def run_seed(job: SweepJob, seed: int) -> dict[str, Any]:
    """Run one seeded episode; return its summary (``summary.json``'s content), with
    ``--traces`` also naming (:data:`UNSTORED_TRACES`) the folder of ``runs/<seed>/`` the
    trace files were written into: the sweep's process moves them into place as it stores
    the summary (:meth:`~snapfit.sweep.folder.SweepFolder.store_run`), so a run that is
    never stored (cut off, abandoned) leaves no trace under a run's names."""
    t0 = time.perf_counter()
    report = run_episode(compiled_task(job), seed, RunOptions(), misclassify=job.misclassify,
                         replan=job.replan)
    summary = report.summary()
    if job.trace_dir is not None:
        folder = new_unstored_dir(Path(job.trace_dir), seed)
        report.result.trace.meta.update({"task": report.task.task, "source": job.file,
                                         "seed": seed})
        try:
            report.result.trace.save(folder)
        except BaseException:
            shutil.rmtree(folder, ignore_errors=True)
            raise
        summary[UNSTORED_TRACES] = str(folder)
    summary["wall_s"] = round(time.perf_counter() - t0, 3)
    return summary


def stored_parts(result: dict[str, Any]) -> tuple[dict[str, Any], Path | None]:
    """A result of :func:`run_seed` as the sweep stores it: the summary, and the folder its
    trace files wait in (None without ``--traces``)."""
    summary = dict(result)
    traces = summary.pop(UNSTORED_TRACES, None)
    return summary, None if traces is None else Path(traces)
