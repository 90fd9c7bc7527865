"""``assembly-run prepare FILE --per-pair N``: the preparatory trials, written as a dataset.

Exit codes: 0 the dataset is written; 1 a worker died or the cluster failed (nothing is
written); 2 bad input (the task file, options); 130 interrupted (nothing is written: the
command remakes the dataset from its seeds).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from dsl.sampling import periods_words, whole_periods
from snapfit.errors import EXIT_FAILED, EXIT_OK, PROG, UsageError, report_interrupted
from snapfit.outdir import check_out_parent, new_run_dir
from snapfit.prepare.dataset import write_dataset
from snapfit.prepare.report import figures, report_lines
from snapfit.prepare.session import MAX_PER_PAIR, Preparation, header_text
from snapfit.subcommand import parse_workers
from snapfit.sweep.cluster import DaskCluster
from snapfit.sweep.pool import LocalPool, SweepPoolError

DEFAULT_OUT = "datasets"
DATASET = "dataset.jsonl"




class PrepareOptionsError(UsageError):
    """Options of ``prepare`` that do not go together or are out of range."""


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "prepare", help="run the peg-in-hole preparatory trials; write a dataset",
        description="Bring the peg into each contact state reachable from S0 (by a recipe "
        "per state, checked against the ground truth), apply each task element (Left, Right, "
        "Downward, CW, CCW) N times with the part's pose and the sensor noise sampled from "
        "the trial's seed, record the sensed Fy, Fz, Mtheta and pose y, z, theta over the "
        "element and "
        "the true initial and next contact states, and write dataset.jsonl (docs/peg_dataset.md), "
        "report.md and report.json into a NEW folder under --out.")
    p.add_argument("file", help="a peg_in_hole task file (its robot, scene, chain and outputs "
                   "are used; its states are not)")
    p.add_argument("--per-pair", type=int, required=True, metavar="N",
                   help="trials per (state, element) pair (0 with --tree-runs: the tree runs "
                   "alone, no recipe rounds)")
    p.add_argument("--concept", type=int, default=100, metavar="M",
                   help="trials of Downward from S0: the measured initial concept "
                   "(default 100)")
    p.add_argument("--first-seed", type=int, default=0, help="added to every trial's seed")
    p.add_argument("--rounds", type=int, default=8, metavar="R",
                   help="at most R rounds of new states (round 1: S0; default 8, more than "
                   "the shipped recipes need)")
    p.add_argument("--tree-runs", type=int, default=0, metavar="N",
                   help="after the rounds, run the file's own tree N times from above the "
                   "hole and record every element it runs as a trial (the states as the tree "
                   "reaches them; the file needs a tree and its model; default 0)")
    p.add_argument("--tree-misclassify", type=float, default=0.0, metavar="P",
                   help="in those runs, swap each label with probability P, so they also "
                   "walk the recovery paths (default 0)")
    p.add_argument("--sample-period", type=float, default=5.0, metavar="MS",
                   help="period of the recorded series [ms], a whole number of control "
                   "periods (default 5)")
    p.add_argument("--workers", type=parse_workers, default=None,
                   help="local processes (default 2; 1 runs in this process)")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="run on the Dask cluster whose scheduler is at ADDRESS")
    p.add_argument("--out", default=DEFAULT_OUT,
                   help=f"parent folder of the new dataset folder (default ./{DEFAULT_OUT})")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.set_defaults(fn=prepare_command)


def _check(args: argparse.Namespace) -> None:
    if args.scheduler is not None and args.workers is not None:
        raise PrepareOptionsError("--workers sizes the local pool; with --scheduler the "
                                  "cluster's own workers run the trials (drop --workers)")
    # --per-pair 0 skips the recipe rounds: a second pass of tree runs alone.
    for flag, value, lo in (("--per-pair", args.per_pair, 0 if args.tree_runs else 1),
                            ("--concept", args.concept, 1),
                            ("--first-seed", args.first_seed, 0),
                            ("--rounds", args.rounds, 1), ("--tree-runs", args.tree_runs, 0)):
        if value < lo:
            also = (" (0 only with --tree-runs N, a pass of tree runs alone)"
                    if flag == "--per-pair" and value == 0 else "")
            raise PrepareOptionsError(f"{flag} is a whole number >= {lo}, not {value}{also}")
    if max(args.per_pair, args.concept) > MAX_PER_PAIR:
        raise PrepareOptionsError(f"--per-pair and --concept are at most {MAX_PER_PAIR} (the "
                                  "seed scheme's room per pair)")
    if not 0.0 <= args.tree_misclassify <= 1.0:
        raise PrepareOptionsError(f"--tree-misclassify is a probability, not "
                                  f"{args.tree_misclassify:g}")


def prepare_command(args: argparse.Namespace) -> int:
    """Run the command; return its exit code (module docstring)."""
    _check(args)
    task, header = header_text(Path(args.file))  # a bad file fails here, before anything
    period_s = task.robot.control_period_s
    decimate = whole_periods(args.sample_period * 1e-3, period_s)
    if decimate is None:  # the rule the tree's router applies to the model it makes
        raise PrepareOptionsError(f"--sample-period {args.sample_period:g} ms is not "
                                  f"{periods_words(period_s)}")
    out = Path(args.out)
    check_out_parent(out)
    if args.tree_runs and task.tree is None:
        raise PrepareOptionsError(f"--tree-runs runs the file's tree; {args.file} has none")
    if args.tree_runs:
        from snapfit.tree_wiring import observation_model
        observation_model(task)  # a missing or unusable model: exit 2 before any trial
    prep = Preparation(Path(args.file), args.per_pair, args.concept, args.first_seed, decimate,
                       args.rounds, args.tree_runs, args.tree_misclassify)
    backend: LocalPool | DaskCluster = (DaskCluster(args.scheduler) if args.scheduler
                                        else LocalPool(args.workers or 2))
    with backend:
        try:
            prep.run(backend, header)
        except KeyboardInterrupt:
            return report_interrupted("nothing written (prepare remakes the dataset from "
                                      "its seeds)")
        except SweepPoolError as e:
            print(f"{PROG}: error: {e}; nothing written", file=sys.stderr)
            return EXIT_FAILED
        workers = backend.workers
    folder = new_run_dir(out, f"{task.task}-prepare")
    write_dataset(folder / DATASET, prep.header(task, decimate * period_s), prep.dataset_rows())
    result = figures(prep, backend.name, workers, str(folder))
    lines = report_lines(result)
    (folder / "report.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    (folder / "report.json").write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print("\n".join(lines))
        print(f"\nwrote {folder}/ ({DATASET}, report.md, report.json)")
    return EXIT_OK
