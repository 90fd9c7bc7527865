"""``assembly-run sweep``: the options checked, the session run, the result printed.

Exit codes: 0 only when every run succeeded AND every verdict agrees with the truth; 1
otherwise (a failed run, a disagreeing verdict, a worker that died, a missing seed); 2 bad
input (the task file, ``--vary``, options that do not go together); 130 interrupted (the
runs finished so far are stored, a second Ctrl-C abandons the runs in progress:
``--resume`` goes on).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from dsl.json_files import finite
from dsl.params import parse_overrides
from learn.sweep_manifest import Manifest, resume_command
from snapfit.errors import EXIT_FAILED, EXIT_OK, PROG, UsageError, report_interrupted
from snapfit.sweep.cluster import DaskCluster
from snapfit.sweep.interruption import RunsAbandoned
from snapfit.sweep.pool import LocalPool, SweepPoolError
from snapfit.sweep.report_md import disagreements, exits_lines, headline, throughput
from snapfit.sweep.session import SweepSession

DEFAULT_SEEDS = 20
MAX_SEEDS = 1_000_000
"""The most seeds one sweep runs (its manifest lists every one; 1e9 was 8 GB of list)."""
DEFAULT_WORKERS = 2
DEFAULT_OUT = "sweeps"


class SweepOptionsError(UsageError):
    """Options of ``sweep`` that do not go together."""


def _manifest(args: argparse.Namespace) -> Manifest:
    """A new sweep's request, checked (nothing made yet)."""
    if args.file is None:
        raise SweepOptionsError("sweep needs a task FILE (or --resume DIR)")
    first = args.first_seed if args.first_seed is not None else 0
    if args.seeds is not None and args.seeds > MAX_SEEDS:
        raise SweepOptionsError(f"--seeds {args.seeds}: a sweep runs at most {MAX_SEEDS:,} "
                                "seeds (split a larger study into sweeps by --first-seed)")
    seeds = list(range(first, first + (args.seeds or DEFAULT_SEEDS)))
    params = tuple(sorted(parse_overrides(args.param).items()))
    return SweepSession.check(args.file, seeds, args.vary or [], args.traces,
                              Path(args.out or DEFAULT_OUT), params, args.misclassify,
                              args.replan)


def _check_options(args: argparse.Namespace) -> None:
    if args.scheduler is not None and args.workers is not None:
        raise SweepOptionsError("--workers sizes the local pool; with --scheduler the "
                                "cluster's own workers run the seeds (drop --workers)")
    if args.resume is not None:
        given = [flag for flag, value in (("--seeds", args.seeds),
                                          ("--first-seed", args.first_seed),
                                          ("--vary", args.vary), ("--out", args.out))
                 if value is not None]
        if args.traces:
            given.append("--traces")
        if args.param:
            given.append("--param")
        if args.misclassify:
            given.append("--misclassify")
        if not args.replan:
            given.append("--no-replan")
        if given:
            raise SweepOptionsError(f"--resume takes the seeds, overrides and folder of the "
                                    f"sweep it resumes (from its sweep.json); drop "
                                    f"{', '.join(given)}")


def _print_text(report: dict[str, Any]) -> None:
    for row in report["rows"]:
        print(f"seed {row['seed']:>4}: {row['status']:<9} {row['cycle_time_s']:6.2f} s  "
              f"peak {row['peak_force_n']:5.1f} N, true {row['peak_contact_force_n']:5.1f} N  "
              f"{row['truth']}  "
              f"{'' if row['success'] else row['reason']}")
    for line in disagreements(report):
        print(f"DISAGREES: {line}")
    print(headline(report))
    for line in exits_lines(report):
        print(line)
    print(throughput(report))
    print(f"wrote {report['folder']}/ (report.md, report.json, runs/<seed>/summary.json)")


def _print_finished(report: dict[str, Any], root: Path, written: tuple[str, ...]) -> None:
    """A resume with nothing to run: said so, what it wrote, and the report's headline."""
    if not written:
        kept = "report.md and report.json are as they were"
    elif len(written) == 1:
        kept = f"{written[0]} was missing: written again from report.json, as it was"
    else:
        kept = "report.md and report.json written from them" + (
            " (no run was timed, so they give no throughput)"
            if report.get("episodes_per_min") is None else
            ", with the throughput measured when they ran")
    print(f"nothing to resume: every seed has a summary ({report['runs']} of "
          f"{len(report['seeds'])} in {root}); {kept}")
    for line in disagreements(report):
        print(f"DISAGREES: {line}")
    print(headline(report))


def sweep_command(args: argparse.Namespace) -> int:
    """Run the command; return its exit code (module docstring)."""
    _check_options(args)
    # A new sweep's bad input is found before a scheduler is dialled or a folder made.
    manifest = _manifest(args) if args.resume is None else None
    with _backend(args) as backend:
        if manifest is None:
            return _run(args, SweepSession.resume(Path(args.resume), args.file), backend)
        session = SweepSession.start(manifest, Path(args.out or DEFAULT_OUT))
        try:
            return _run(args, session, backend)
        except Exception:
            # A refusal the checks before the folder did not foresee, raised by the first
            # run: the folder this command made, with no run in it, goes with the error.
            session.folder.remove_unrun()
            raise


def _backend(args: argparse.Namespace) -> LocalPool | DaskCluster:
    if args.scheduler is not None:
        return DaskCluster(args.scheduler)
    return LocalPool(args.workers or DEFAULT_WORKERS)


def _run(args: argparse.Namespace, session: SweepSession,
         backend: LocalPool | DaskCluster) -> int:
    root = session.folder.root
    if args.resume is not None and not session.folder.missing_seeds():
        report, written = session.report_of_finished(backend.name, backend.workers)
        if args.json:
            print(json.dumps(finite(report), indent=2))
        else:
            _print_finished(report, root, written)
        return _exit_code(report)
    hint = f"go on with: {resume_command(root)}"
    try:
        report = session.run(backend)
    except KeyboardInterrupt as e:
        done = len(session.folder.summaries())
        return report_interrupted(f"{_abandoned(e)}{done} of "
                                  f"{len(session.folder.manifest.seeds)} runs stored in "
                                  f"{root}; {hint}")
    except SweepPoolError as e:
        done = len(session.folder.summaries())
        print(f"{PROG}: error: {e}: {done} of {len(session.folder.manifest.seeds)} runs "
              f"stored in {root}; {hint}", file=sys.stderr)
        return EXIT_FAILED
    if session.stopped_when_whole:
        print(f"note: stopped after every run was stored: the sweep is whole and its report "
              f"is written in {root}", file=sys.stderr)
    if args.json:
        print(json.dumps(finite(report), indent=2))
    else:
        _print_text(report)
    return _exit_code(report)


def _abandoned(interrupt: KeyboardInterrupt) -> str:
    """What a second Ctrl-C abandoned, as the interruption line says it first: ``the 2
    runs in progress were abandoned (seeds 4, 5); `` (nothing after a first Ctrl-C alone)."""
    if not isinstance(interrupt, RunsAbandoned) or not interrupt.seeds:
        return ""
    seeds = ", ".join(str(s) for s in interrupt.seeds)
    if len(interrupt.seeds) == 1:
        return f"the run in progress was abandoned (seed {seeds}); "
    return f"the {len(interrupt.seeds)} runs in progress were abandoned (seeds {seeds}); "


def _exit_code(report: dict[str, Any]) -> int:
    """0 when every seed has its summary, every run succeeded and every verdict agrees
    with the truth; else 1 (the module docstring)."""
    n = report["runs"]
    clean = (not report["missing_seeds"] and report["success"] == n
             and report["verdict_agrees_with_truth"] == n)
    return EXIT_OK if clean else EXIT_FAILED
