"""Measure where a peg-in-hole task leaves the peg: the contact state at the end of each run.

``python -m snapfit.peg_survey tasks/peg_downward.task --seeds 100 --workers 2`` runs the
seeds on a process pool (each run reproducible from its seed alone) and counts the ground
truth's contact state at the end (``sim_truth.contact_state``): for Downward from S0 under
the declared uncertainty, that is the measured initial concept (docs/peg_in_hole.md).
``--at STATE`` reads the truth when STATE is entered instead (the run pauses there):
``--at rest`` is the contact state at the tick Downward stopped.
"""

from __future__ import annotations

import argparse
import collections
import functools
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import dsl
from dsl.errors import Diagnostic, SnapfitError, TaskFileError
from runtime.run_options import RunOptions
from sim import PEG_CONTACT_STATES
from snapfit.runner import compile_for_scene, run_episode
from snapfit.subcommand import parse_workers
from solver.compile import CompiledTask

_NAMES = {s.id: s.name for s in PEG_CONTACT_STATES}


@functools.lru_cache(maxsize=4)
def _compiled(path: str) -> CompiledTask:
    return compile_for_scene(dsl.load(Path(path)))


def _one(args: tuple[str, int, str | None]) -> dict[str, Any]:
    path, seed, at = args
    report = run_episode(_compiled(path), seed, RunOptions(stop_at=at))
    s = report.summary()
    return {"seed": seed, "status": s["status"], "reason": s["reason"],
            "cycle_time_s": s["cycle_time_s"], "peak_force_n": s["peak_force_n"],
            "sim_truth": s["sim_truth"], "sampled_uncertainties": s["sampled_uncertainties"]}


def survey(path: Path, seeds: list[int], workers: int, at: str | None = None) -> dict[str, Any]:
    """Run every seed of a ``peg_in_hole`` task; count the end states (or the states on
    entering ``at``)."""
    task = dsl.load(path)
    if at is not None and at not in task.states:
        raise TaskFileError([Diagnostic(f"--at {at}: the task has no state '{at}'; states are "
                                        f"{', '.join(task.states)}", None, "states")])
    if task.scene.name != "peg_in_hole":
        raise TaskFileError([Diagnostic(
            f"the survey counts peg-in-hole contact states; this task's scene is "
            f"'{task.scene.name}' (use assembly-run sweep)", task.scene.pos, "scene.name")])
    jobs = [(str(path), s, at) for s in seeds]
    if workers <= 1:
        rows = [_one(j) for j in jobs]
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            rows = list(pool.map(_one, jobs))
    counts = collections.Counter(r["sim_truth"]["contact_state"] for r in rows)
    statuses = collections.Counter(r["status"] for r in rows)
    exits = collections.Counter(r["reason"].rsplit(" on ", 1)[-1] for r in rows)
    return {
        "task": str(path), "at": at or "the end", "runs": len(rows),
        "statuses": dict(statuses),
        "exits": dict(exits.most_common()),
        "peak_force_n_max": round(max(r["peak_force_n"] for r in rows), 2),
        "end_states": [{"state": k, "name": _NAMES.get(k, k), "runs": v,
                        "share": round(v / len(rows), 3)} for k, v in counts.most_common()],
        "rows": rows,
    }


def text(result: dict[str, Any]) -> str:
    lines = [f"{result['task']}: {result['runs']} runs, statuses {result['statuses']}, "
             f"truth read at {result['at']}",
             "exits: " + ", ".join(f"{k} x{v}" for k, v in result["exits"].items()),
             f"peak force max {result['peak_force_n_max']} N",
             f"{'state':<10}{'name':<24}{'runs':>6}{'share':>8}"]
    for row in result["end_states"]:
        lines.append(f"{row['state']:<10}{row['name']:<24}{row['runs']:>6}{row['share']:>8.1%}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m snapfit.peg_survey", description=__doc__)
    ap.add_argument("file", type=Path)
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--workers", type=parse_workers, default=1)
    ap.add_argument("--at", metavar="STATE", default=None,
                    help="read the truth on entering STATE instead of at the end")
    ap.add_argument("--json", action="store_true", help="print the result (rows too) as JSON")
    args = ap.parse_args(argv)
    if args.seeds < 1 or args.workers < 1 or args.first_seed < 0:
        ap.error("--seeds and --workers must be at least 1, --first-seed at least 0")
    try:
        result = survey(args.file, list(range(args.first_seed, args.first_seed + args.seeds)),
                        args.workers, args.at)
    except SnapfitError as e:
        print(e, file=sys.stderr)
        return 2
    print(json.dumps(result, indent=2) if args.json else text(result))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
