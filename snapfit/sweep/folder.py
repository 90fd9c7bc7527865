"""A sweep's folder: its manifest, one ``runs/<seed>/summary.json`` per finished run, the report.

Layout::

    <task>-sweep-<UTC time>/
        sweep.json               what was asked: task text, seeds, overrides (versioned JSON;
                                 read by learn.sweep_manifest, the one reader of it)
        runs/<seed>/summary.json each run's summary, written the moment the run finishes
        runs/<seed>/summary.damaged.json  a damaged summary a resume kept aside (-2, -3, ...)
        runs/<seed>/trace.csv    (+ trace.json) only with --traces
        runs/<seed>/.unstored-*/ a run's trace files until its summary is stored (below)
        runs/<seed>/trace.damaged.csv     (+ .json) the damaged summary's traces, its number
        report.json, report.md   the figures, written when every seed has its summary
        *.png                    the report's plots

A run is stored when its summary is: the summary is written last, to a temporary name and
renamed into place, so a sweep killed at any moment leaves each run either complete or
absent, never half written, and ``--resume`` runs exactly the seeds that have no summary.
With ``--traces`` a worker writes its run's trace files into a new ``.unstored-*`` folder
of ``runs/<seed>/``; the sweep's process renames them into place just before the summary
(:meth:`SweepFolder.store_run`). A run cut off or abandoned before it was stored so leaves
its traces only there, and a kill between those renames (or a folder from an older
snapfit, whose workers wrote the traces in place) leaves trace files with no summary: a
resume removes both, saying so for the second (:meth:`SweepFolder.clear_unstored`), and
runs the seed again. A summary that is damaged (not JSON, another shape, another seed's) is
kept aside under a name that says so, never over an earlier one, with its run's trace
files under the same number, and its seed runs again. The report is derived from ``runs/``
and is rewritten by a resume; nothing else in the folder is ever overwritten.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import stat
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from dsl.embedded import EmbeddedTask
from dsl.json_files import JsonFileError, UnreadableFileError, read_json_file
from learn.errors import SweepManifestError
from learn.run_summary import summary_problem
from learn.sweep_manifest import MANIFEST, Manifest, read_manifest
from snapfit.errors import UsageError
from snapfit.outdir import new_run_dir
from snapfit.sweep.figures import REPORT_FORMAT, REPORT_VERSION

TRACE_FILES = ("trace.csv", "trace.json")
"""What a run of a sweep with ``--traces`` writes beside its summary."""
SUMMARY = "summary.json"
REPORT_JSON, REPORT_MD = "report.json", "report.md"
DAMAGED = "damaged"
"""The word in the name of a file a resume kept aside (:func:`_damaged_name`)."""
UNSTORED = ".unstored-"
"""The start of the name of a folder in ``runs/<seed>/`` holding a run's trace files until
the run is stored (hidden: no reader of a run's files looks at it)."""


def new_unstored_dir(runs_dir: Path, seed: int) -> Path:
    """A NEW folder in ``runs_dir/<seed>/`` for one run's trace files until it is stored
    (its own name: a run abandoned on a cluster that finishes late writes into its own)."""
    folder = runs_dir / str(seed)
    folder.mkdir(parents=True, exist_ok=True)
    return Path(tempfile.mkdtemp(prefix=UNSTORED, dir=folder))


class SweepFolderError(UsageError):
    """``--resume DIR`` is not a sweep folder, or its manifest cannot be read."""


def _unreplaceable(path: Path, readable: bool) -> str | None:
    """Why a run's file at ``path`` may not be replaced by a rerun (in words), or None:
    absent, a regular file (that can be read, with ``readable``) or a link (a rename
    replaces the link, never what it points to)."""
    try:
        info = path.lstat()
    except FileNotFoundError:
        return None
    except OSError as e:
        return f"a file that cannot be looked at ({e.strerror})"
    if stat.S_ISLNK(info.st_mode):
        return None
    if stat.S_ISDIR(info.st_mode):
        return "a folder"
    if not stat.S_ISREG(info.st_mode):
        return "a pipe or a device, not a regular file"
    if readable and not os.access(path, os.R_OK):
        return "a file that cannot be read (permission denied): it may be a finished run"
    return None


def _read_summary(path: Path, seed: int) -> tuple[dict[str, Any] | None, str | None]:
    """(the summary, None) of ``seed`` at ``path``; (None, why it is damaged, in words) for
    a regular file or link that is not one (not JSON, another shape, another seed's);
    (None, None) where there is none or it cannot be read (``check_resumable`` says why)."""
    try:
        if not stat.S_ISREG(path.lstat().st_mode) and not path.is_symlink():
            return None, None
        if path.is_symlink() and not path.exists():  # kept aside like a damaged file
            return None, f"a link to {os.readlink(path)}, which is not there"
        data = read_json_file(path, "a run summary")
    except (OSError, UnreadableFileError):
        return None, None
    except JsonFileError as e:
        return None, str(e)
    problem = summary_problem(data)
    if problem is None and data.get("seed") != seed:
        problem = f"the summary of seed {data.get('seed')}, not of seed {seed}"
    return (data, None) if problem is None else (None, problem)


def _damaged_name(name: str, n: int) -> str:
    """``summary.json`` kept aside the ``n``-th time: ``summary.damaged.json``, then
    ``summary.damaged-2.json``, ...; ``trace.csv``: ``trace.damaged.csv``, ``-2``, ..."""
    stem, suffix = name.rsplit(".", 1)
    return f"{stem}.{DAMAGED}{'' if n == 1 else f'-{n}'}.{suffix}"


def _damaged_number(name: str, kept: str) -> int | None:
    """The ``n`` of :func:`_damaged_name` that named ``kept`` after ``name``
    (``summary.damaged-2.json``: 2); None for a name it never gives."""
    stem, suffix = name.rsplit(".", 1)
    found = re.fullmatch(rf"{re.escape(stem)}\.{DAMAGED}(?:-([0-9]+))?\.{re.escape(suffix)}",
                         kept)
    n = int(found[1] or 1) if found else None
    return n if n is not None and _damaged_name(name, n) == kept else None


@dataclass(frozen=True)
class RemovedTraces:
    """Trace files a resume removed from a run folder with no summary: its seed and the
    files (the run was cut off between its traces and its summary; it runs again)."""

    seed: int
    files: tuple[Path, ...]


@dataclass(frozen=True)
class KeptSummary:
    """A damaged summary kept aside: its seed, where it is now, what is wrong with it, and
    where its run's trace files (with --traces) were kept beside it, under its number."""

    seed: int
    path: Path
    problem: str
    traces: tuple[Path, ...] = ()


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


class SweepFolder:
    """One sweep's folder on disk (see the module docstring)."""

    def __init__(self, root: Path, manifest: Manifest) -> None:
        self.root = root
        self.manifest = manifest

    @property
    def manifest_path(self) -> Path:
        return self.root / MANIFEST

    @property
    def runs_dir(self) -> Path:
        return self.root / "runs"

    @property
    def task_text(self) -> EmbeddedTask:
        """The task text the sweep runs, where it is kept: a refusal of it names this
        folder's manifest and its key ``source``, not the task file it was read from."""
        return self.manifest.task_text(self.manifest_path)

    @classmethod
    def create(cls, parent: Path, manifest: Manifest) -> SweepFolder:
        """A NEW folder under ``parent`` holding ``manifest``."""
        root = new_run_dir(parent, f"{manifest.task}-sweep")
        (root / "runs").mkdir()
        _write_atomic(root / MANIFEST, json.dumps(manifest.to_json(), indent=2) + "\n")
        return cls(root, manifest)

    def remove_unrun(self) -> bool:
        """Remove this folder if it holds only what :meth:`create` made (the manifest and
        an empty ``runs/``): a new sweep that failed before any run was stored leaves no
        folder that looks like a sweep. Return whether it was removed; a folder holding
        anything else is left as it is."""
        try:
            if {p.name for p in self.root.iterdir()} != {MANIFEST, "runs"} or any(
                    self.runs_dir.iterdir()):
                return False
            self.manifest_path.unlink()
            self.runs_dir.rmdir()
            self.root.rmdir()
        except OSError:
            return False
        return True

    @classmethod
    def open(cls, root: Path) -> SweepFolder:
        """An existing sweep folder (``--resume``): its manifest read by the one reader of
        it (:func:`learn.sweep_manifest.read_manifest`), a refusal in its words."""
        try:
            return cls(root, read_manifest(root))
        except SweepManifestError as e:
            raise SweepFolderError(str(e)) from None

    def store_run(self, summary: dict[str, Any], traces: Path | None = None) -> Path:
        """Store one finished run and return its summary's path: the trace files waiting in
        ``traces`` (a folder of :func:`new_unstored_dir`; None without ``--traces``)
        renamed into place, then the summary, written atomically, last: the run is stored
        when its summary is."""
        folder = self.runs_dir / str(int(summary["seed"]))
        folder.mkdir(parents=True, exist_ok=True)
        if traces is not None:
            for name in TRACE_FILES:
                os.replace(traces / name, folder / name)
            traces.rmdir()
        path = folder / SUMMARY
        _write_atomic(path, json.dumps(summary, indent=2) + "\n")
        return path

    def summaries(self) -> dict[int, dict[str, Any]]:
        """Every stored summary of this sweep's seeds, by seed (a damaged one counts as
        missing, so a resume runs that seed again)."""
        out: dict[int, dict[str, Any]] = {}
        for seed in self.manifest.seeds:
            data = _read_summary(self.runs_dir / str(seed) / SUMMARY, seed)[0]
            if data is not None:
                out[seed] = data
        return out

    def keep_damaged(self) -> list[KeptSummary]:
        """Move each damaged summary of this sweep's seeds aside, to
        ``runs/<seed>/summary.damaged.json`` (``-2``, ``-3``, ... when an earlier one is
        kept there), and with --traces its run's ``trace.csv`` and ``trace.json`` to
        ``trace.damaged.csv`` and ``trace.damaged.json`` under the same number (the first
        that none of the three has), so the rerun of its seed replaces nothing; return
        what was moved."""
        kept = []
        for seed in self.manifest.seeds:
            path = self.runs_dir / str(seed) / SUMMARY
            problem = _read_summary(path, seed)[1]
            if problem is None:
                continue
            # The summary last: a resume stopped by a rename that fails leaves it, so the
            # next one keeps aside what is left (its traces were lost to the rerun else).
            names = (*(TRACE_FILES if self.manifest.traces else ()), SUMMARY)
            n = 1
            while any(os.path.lexists(path.with_name(_damaged_name(name, n)))
                      for name in names):
                n += 1
            moved: list[Path] = []
            for name in names:
                here = path.with_name(name)
                if name != SUMMARY and not os.path.lexists(here):
                    continue
                aside = here.with_name(_damaged_name(name, n))
                try:
                    os.rename(here, aside)
                except OSError as e:
                    done = (f" ({', '.join(m.name for m in moved)} kept aside already)"
                            if moved else "")
                    raise SweepFolderError(
                        f"{here}: seed {seed}'s summary is damaged ({problem}), and this "
                        f"cannot be kept aside as {aside.name} ({e.strerror}){done}; no "
                        "seed was run") from e
                moved.append(aside)
            kept.append(KeptSummary(seed, moved[-1], problem, tuple(moved[:-1])))
        return kept

    def clear_unstored(self) -> list[RemovedTraces]:
        """Remove what runs that were never stored left in ``runs/``: every
        ``.unstored-*`` folder, and with --traces the trace files of each seed that has no
        summary (a run cut off between its traces and its summary, or the traces an older
        snapfit's worker wrote in place); return the trace files removed, by seed. Called
        by a resume after :meth:`keep_damaged` (which keeps a damaged summary's traces)."""
        removed = []
        done = self.summaries()
        for seed in self.manifest.seeds:
            folder = self.runs_dir / str(seed)
            if not folder.is_dir():
                continue
            for left in folder.glob(f"{UNSTORED}*"):
                shutil.rmtree(left, ignore_errors=True)
            if not self.manifest.traces or seed in done or os.path.lexists(folder / SUMMARY):
                continue
            files = tuple(folder / n for n in TRACE_FILES if os.path.lexists(folder / n))
            for path in files:
                try:
                    path.unlink()
                except OSError as e:
                    raise SweepFolderError(
                        f"{path}: seed {seed}'s run was cut off before its summary was "
                        f"stored, and this trace of it cannot be removed ({e.strerror}); no "
                        "seed was run") from e
            if files:
                removed.append(RemovedTraces(seed, files))
        return removed

    def damaged_kept(self) -> list[KeptSummary]:
        """Every damaged summary kept aside in this sweep's run folders (by this resume or
        an earlier one), by seed, as the report lists them, each with its run's trace files
        kept beside it under its number (those of them that are there)."""
        out = []
        for seed in self.manifest.seeds:
            folder = self.runs_dir / str(seed)
            pattern = _damaged_name(SUMMARY, 1).replace(f"{DAMAGED}.", f"{DAMAGED}*.")
            found = folder.glob(pattern) if folder.is_dir() else iter(())
            for path in sorted(found, key=lambda p: (len(p.name), p.name)):
                problem = _read_summary(path, seed)[1]
                kept = problem if problem is not None else "(it now reads as a summary)"
                n = _damaged_number(SUMMARY, path.name)
                traces = () if n is None else tuple(
                    t for t in (folder / _damaged_name(name, n) for name in TRACE_FILES)
                    if os.path.lexists(t))
                out.append(KeptSummary(seed, path, kept, traces))
        return out

    def check_resumable(self) -> None:
        """Refuse (exit 2, before any seed runs) a resume that could not store a seed it
        runs again, or would replace what the sweep did not write: a ``runs/<seed>`` that
        is no folder, a summary (or, with --traces, a trace file) that is a folder or no
        regular file, a summary that cannot be read. A readable summary that is damaged
        (not JSON, another shape) is the sweep's own file: :meth:`keep_damaged` keeps it
        aside and its seed runs again."""
        if self.runs_dir.exists() and not self.runs_dir.is_dir():
            raise SweepFolderError(f"{self.runs_dir}: the runs' folder goes here, but this is "
                                   "a file; move it out of the way and resume again (nothing "
                                   "was run or written)")
        done = self.summaries()
        names = (SUMMARY, *TRACE_FILES) if self.manifest.traces else (SUMMARY,)
        for seed in self.manifest.seeds:
            if seed in done:
                continue
            folder = self.runs_dir / str(seed)
            again = (f"move it out of the way and resume again (seed {seed} then runs "
                     "again; nothing was run or written)")
            if folder.exists() and not folder.is_dir():
                raise SweepFolderError(f"{folder}: seed {seed}'s run folder goes here, but "
                                       f"this is a file; {again}")
            for name in names:
                problem = _unreplaceable(folder / name, readable=name == SUMMARY)
                if problem is not None:
                    what = "summary" if name == SUMMARY else "trace"
                    raise SweepFolderError(f"{folder / name}: seed {seed}'s {what} goes here, "
                                           f"but this is {problem}; {again}")

    def missing_seeds(self) -> list[int]:
        done = self.summaries()
        return [s for s in self.manifest.seeds if s not in done]

    def read_report(self) -> dict[str, Any] | None:
        """The report.json written last, as stored; None if there is none or it cannot be
        read as a report of this version (a resume then writes it again)."""
        try:
            data = read_json_file(self.root / REPORT_JSON, "a sweep's report")
        except (JsonFileError, UnreadableFileError, OSError):
            return None
        if (not isinstance(data, dict) or data.get("format") != REPORT_FORMAT
                or data.get("version") != REPORT_VERSION):
            return None
        return data

    def write_text(self, name: str, text: str) -> Path:
        """Write a report file (derived data, rewritten by a resume)."""
        path = self.root / name
        _write_atomic(path, text)
        return path
