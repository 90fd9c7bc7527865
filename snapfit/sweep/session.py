"""One ``assembly-run sweep`` from the request to the report.

:meth:`SweepSession.check` finds everything that can be wrong with a new request (the task
file, ``--vary``, ``--out``, the scene) before :meth:`SweepSession.start` makes the folder,
so bad input leaves nothing behind; :meth:`SweepSession.resume` opens an existing folder.
:meth:`SweepSession.run` runs the missing seeds on a local pool or a Dask cluster, storing
each summary as it arrives, then writes the report.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path
from typing import Any

import dsl
from dsl.errors import TaskFileError
from dsl.json_files import finite
from dsl.key_paths import key_path
from dsl.model import Task
from dsl.params import ParamError
from learn.sweep_manifest import Manifest
from snapfit.errors import UsageError
from snapfit.outdir import check_out_parent
from snapfit.sweep.cluster import DaskCluster
from snapfit.sweep.figures import REPORT_FORMAT, REPORT_VERSION, figures
from snapfit.sweep.folder import REPORT_JSON, REPORT_MD, SUMMARY, SweepFolder, SweepFolderError
from snapfit.sweep.given_folder import check_given_sweep
from snapfit.sweep.job import SweepJob, checked_compile, stored_parts
from snapfit.sweep.plots import write_plots
from snapfit.sweep.pool import LocalPool
from snapfit.sweep.progress import Progress
from snapfit.sweep.report_md import report_markdown
from snapfit.sweep.vary import (
    describe,
    far_beyond_notes,
    parse_range,
    parse_vary,
    vary_of,
    vary_where,
)
from snapfit.tree_wiring import tree_options_note, tree_router
from solver.errors import SolverError


class ResumeMismatchError(UsageError):
    """``--resume`` was given a task file (or options) other than the sweep's own."""


def _vary_pairs(items: list[str]) -> tuple[tuple[str, str], ...]:
    """``NAME=RANGE`` texts as ``(name, range)`` pairs, as the manifest stores them."""
    pairs = []
    for item in items:
        name, _, text = item.partition("=")
        pairs.append((name.strip(), text.strip()))
    return tuple(pairs)


def _stored_task(folder: SweepFolder) -> Task:
    """The task a sweep folder's manifest keeps, with its overrides, checked before a seed
    runs (a hand-edited ``sweep.json``): a refusal of the kept text is placed in the
    manifest (its key ``source``, the line and column there), never at the task file it
    was read from; one of an override names the manifest's key, not the ``--vary`` or
    ``--param`` the resuming command did not give."""
    m, where = folder.manifest, folder.manifest_path
    try:
        task = folder.task_text.load(dict(m.params))[0]
    except ParamError as e:
        # The override as the manifest keeps it, at its key params.NAME (its diagnostic
        # says "--param NAME=TEXT", which the resuming command did not give).
        raise SweepFolderError(f"{where}: {key_path('params', e.name)}: {e.reason} (the "
                               "manifest keeps the sweep's --param overrides: undo the edit, "
                               "or start a new sweep)") from e
    vary_of(m.vary, task, str(where))
    return task


def _check_scene(folder: SweepFolder, task: Task, job: SweepJob) -> None:
    """What a new sweep checks before it makes its folder (the tree's observation model,
    the model files, the scene, the robot, the compile), checked for the kept text before
    a seed runs again; a refusal is placed in the manifest, as :func:`_stored_task` places
    the load's."""
    text = folder.task_text
    try:
        tree_router(task, seed=0)
        checked_compile(job)
    except TaskFileError as e:
        raise TaskFileError(text.placed(e.diagnostics, task)) from None
    except SolverError as e:
        raise SweepFolderError(f"{text.host}: {text.key}: the task the sweep keeps cannot be "
                               f"compiled: {e}") from e


# The keys of a report that say how and where its runs ran, not what they gave: a resume
# with nothing to run keeps report.json's (the throughput measured when the seeds ran).
_THROUGHPUT_KEYS = ("folder", "backend", "workers", "runs_this_invocation", "wall_s",
                    "episodes_per_min")


def _as_json(value: Any) -> Any:
    return json.loads(json.dumps(finite(value)))


def _figures_of(report: dict[str, Any]) -> Any:
    """A report's keys but its throughput's, as JSON."""
    return _as_json({k: v for k, v in report.items() if k not in _THROUGHPUT_KEYS})


def _measured_throughput(stored: dict[str, Any], fresh: dict[str, Any]
                         ) -> dict[str, Any] | None:
    """The throughput keys of report.json (``stored``) if they are numbers and its rows are
    those of the stored summaries (``fresh``'s): the throughput measured when those runs
    ran, kept by a resume that runs none; else None (a hand edit, or no report)."""
    def number(v: Any) -> bool:
        return isinstance(v, int | float) and not isinstance(v, bool)

    if _as_json(stored.get("rows")) != _as_json(fresh["rows"]):
        return None
    if not all(number(stored.get(k)) for k in ("workers", "runs_this_invocation", "wall_s")):
        return None
    if stored.get("episodes_per_min") is not None and not number(stored["episodes_per_min"]):
        return None
    return {k: stored[k] for k in _THROUGHPUT_KEYS if k in stored and k != "folder"}


class SweepSession:
    """A sweep folder with the job its seeds run."""

    def __init__(self, folder: SweepFolder) -> None:
        self.folder = folder
        self.stopped_when_whole = False
        """A Ctrl-C reached :meth:`run` after every seed was stored: the report is written."""
        m = folder.manifest
        trace_dir = str(folder.runs_dir.resolve()) if m.traces else None
        self.job = SweepJob(source=m.source, file=m.task_file, vary=m.vary, trace_dir=trace_dir,
                            params=m.params, misclassify=m.misclassify,
                            replan=m.replan)

    @staticmethod
    def check(file: str, seeds: list[int], vary: list[str], traces: bool,
              out: Path, params: tuple[tuple[str, str], ...] = (),
              misclassify: float = 0.0, replan: bool = True) -> Manifest:
        """Everything that can be wrong with a new sweep's request, found before anything
        is made: the task file, ``--vary``, ``--out``, the model files the task names, the
        scene. Returns the manifest."""
        path = Path(file)
        task = dsl.load(path, dict(params))  # a bad file or --param fails here, once
        overrides = parse_vary(vary, task)  # so does a bad --vary, listing the names
        for far in far_beyond_notes(overrides, task):
            print(far, file=sys.stderr)
        tree_router(task, seed=0)  # and a tree without its observation model
        if (note := tree_options_note(task, misclassify, replan)) is not None:
            print(note, file=sys.stderr)
        check_out_parent(out)
        # The file as typed and the folder it was typed in: a resume from another folder
        # still finds the files the text names beside it (a robot's MJCF, a snap or
        # observation model), and a folder copied to another checkout, from its root.
        manifest = Manifest(task=task.task, file=file, source=path.read_text(encoding="utf-8"),
                            seeds=tuple(seeds), vary=_vary_pairs(vary), traces=traces,
                            params=params, misclassify=misclassify, replan=replan,
                            cwd=os.getcwd())
        # The model files and the compile here, once: their errors show before the folder
        # is made, and the native tick is in the cache (and, forked, in the local workers)
        # before they start.
        checked_compile(SweepJob(source=manifest.source, file=manifest.task_file,
                               vary=manifest.vary,
                               params=params))
        return manifest

    @classmethod
    def start(cls, manifest: Manifest, out: Path) -> SweepSession:
        """A NEW sweep folder under ``out`` for a checked request."""
        return cls(SweepFolder.create(out, manifest))

    @classmethod
    def resume(cls, folder: Path, file: str | None) -> SweepSession:
        """An existing sweep folder; ``file``, if given, must hold the sweep's task text."""
        check_given_sweep(folder, f"--resume {folder}")
        opened = SweepFolder.open(folder)
        task = _stored_task(opened)
        opened.check_resumable()
        if file is not None:
            dsl.load(Path(file))
            text = Path(file).read_text(encoding="utf-8")
            if text != opened.manifest.source:
                raise ResumeMismatchError(
                    f"{file} is not the task the sweep in {folder} ran (its text differs); "
                    f"resume without FILE to run the sweep's own copy, or start a new sweep")
        session = cls(opened)
        if opened.missing_seeds():
            # Here, not on a worker: a refusal is then placed in the manifest, once.
            _check_scene(opened, task, session.job)
        # Last: a refused resume leaves the folder as it was.
        for kept in opened.keep_damaged():
            traces = (f", its run's traces as {' and '.join(str(t) for t in kept.traces)}"
                      if kept.traces else "")
            print(f"note: {opened.runs_dir / str(kept.seed) / SUMMARY} was damaged "
                  f"({kept.problem}): kept as {kept.path}{traces}; seed {kept.seed} runs "
                  "again", file=sys.stderr)
        for removed in opened.clear_unstored():
            names = " and ".join(p.name for p in removed.files)
            print(f"note: {removed.files[0].parent} held {names} but no {SUMMARY} (the run "
                  f"was cut off before it was stored): removed; seed {removed.seed} runs "
                  "again", file=sys.stderr)
        return session

    def run(self, backend: LocalPool | DaskCluster, progress: bool = True) -> dict[str, Any]:
        """Run the seeds that have no summary yet on ``backend``, storing each summary as
        it arrives; then write and return the report."""
        done = self.folder.summaries()
        missing = [s for s in self.folder.manifest.seeds if s not in done]
        bar = (Progress(len(self.folder.manifest.seeds), len(done),
                        sum(bool(s["success"]) for s in done.values())) if progress else None)
        workers = backend.workers  # at the start: a cluster may lose or gain workers
        t0 = time.perf_counter()
        try:
            for result in backend.results(self.job, missing):
                summary, traces = stored_parts(result)
                self.folder.store_run(summary, traces)
                if bar is not None:
                    bar.add(summary)
        except KeyboardInterrupt:
            if self.folder.missing_seeds():
                raise
            # Every seed is stored: the sweep is whole, so its report is written as if
            # the stop had not been asked for (it said 'interrupted' and left no report).
            self.stopped_when_whole = True
        finally:
            if bar is not None:
                bar.close()
        wall = time.perf_counter() - t0
        return self.write_report(backend.name, workers, len(missing), wall)

    def write_report(self, backend: str, workers: int, ran: int, wall_s: float
                     ) -> dict[str, Any]:
        """Compute the figures from every stored summary; write report.json, .md, plots."""
        return self._write(self._report(backend, workers, ran, wall_s))

    def _write(self, report: dict[str, Any]) -> dict[str, Any]:
        self._write_markdown(report)
        self.folder.write_text(REPORT_JSON, json.dumps(finite(report), indent=2) + "\n")
        return report

    def _report(self, backend: str, workers: int, ran: int, wall_s: float) -> dict[str, Any]:
        """The report of every stored summary (``ran`` runs of this invocation in ``wall_s``
        [s] give its throughput)."""
        m = self.folder.manifest
        done = self.folder.summaries()
        body = figures(list(done.values()))
        report: dict[str, Any] = {
            "format": REPORT_FORMAT, "version": REPORT_VERSION,
            "task": m.task, "file": m.file, "folder": str(self.folder.root),
            "seeds": list(m.seeds),
            "missing_seeds": [s for s in m.seeds if s not in done],
            "varied_uncertainties": {
                k: describe(parse_range(v, vary_where(k, str(self.folder.manifest_path))))
                for k, v in m.vary},
            "params": dict(m.params),
            **({"misclassify": m.misclassify} if m.misclassify else {}),
            **({} if m.replan else {"replan": False}),
            "backend": backend, "workers": workers,
            "runs_this_invocation": ran, "wall_s": round(wall_s, 3),
            "episodes_per_min": round(60.0 * ran / wall_s, 2) if ran and wall_s > 0 else None,
            "damaged_summaries_kept": [
                {"seed": k.seed, "file": str(k.path.relative_to(self.folder.root)),
                 "problem": k.problem,
                 "traces": [str(t.relative_to(self.folder.root)) for t in k.traces]}
                for k in self.folder.damaged_kept()],
            **body,
        }
        return report

    def _write_markdown(self, report: dict[str, Any]) -> None:
        plots = write_plots(report, self.folder.root)
        self.folder.write_text(REPORT_MD, report_markdown(report, [p.name for p in plots]))

    def report_of_finished(self, backend: str, workers: int
                           ) -> tuple[dict[str, Any], tuple[str, ...]]:
        """A resume with nothing to run (every seed has its summary): the report and the
        names of the report files written. The report is report.json's, with the
        throughput measured when the seeds ran, if it is that of the stored summaries
        (every figure theirs): nothing is written but a missing report.md (from it). Else it
        is written anew from the summaries (a report of an older snapfit that lacks a
        figure, a hand edit of one: the report.md made from it would fail), keeping the
        throughput measured if its rows are the summaries' and its throughput numbers; else
        with no throughput (``episodes_per_min`` null, as no run was timed), never one made
        up."""
        stored = self.folder.read_report()
        fresh = self._report(backend, workers, 0, 0.0)
        kept = None if stored is None else _measured_throughput(stored, fresh)
        if stored is not None and kept is not None and _figures_of(stored) == _figures_of(fresh):
            if (self.folder.root / REPORT_MD).is_file():
                return stored, ()
            self._write_markdown(stored)
            return stored, (REPORT_MD,)
        # Written anew: an older report (a figure it lacks, state_exits), a hand edit of a
        # figure, no report; the throughput measured when its runs ran kept if there is one.
        return self._write(fresh | (kept or {})), (REPORT_MD, REPORT_JSON)
