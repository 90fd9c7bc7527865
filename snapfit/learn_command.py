"""``assembly-run learn ...``: offline learning from sweep folders (the :mod:`learn` package).

``learn snap --from SWEEP --out MODEL.json`` fits the snap detector; ``learn snap --evaluate
MODEL --from SWEEP [--json] [--plot PNG]`` measures it on other runs. Other learners add a
sub-subcommand to the same ``learn`` parser (:func:`add_learn_parser`).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from learn import ModelError, SnapModel
from learn.sample_size import SHIPPED_SNAP_MODEL_SNAPS, few_note
from learn.snap import (
    RunEvaluation,
    UnknownStateError,
    evaluate,
    fit_layout,
    learn_from_runs,
    other_task_note,
)
from learn.snap_model import COV_KINDS
from learn.sweep_manifest import unrun_note
from learn.traces import SweepRuns, read_sweep
from snapfit.errors import UsageError
from snapfit.outdir import check_plot_path, refuse_existing
from snapfit.subcommand import add_command, json_option
from snapfit.sweep.given_folder import check_given_sweep


class LearnInputError(UsageError):
    """A training folder or model that cannot be used (the user's to fix: exit 2)."""


DEFAULT_COV = "diag"
DEFAULT_P = 0.99
DEFAULT_STATES = ("push", "seat", "lift")

FIT_OPTIONS = {"--out": "out", "--cov": "cov", "--p": "p"}
"""The options only fitting reads (``--flag``: its ``args`` attribute)."""
EVALUATE_OPTIONS = {"--states": "states", "--plot": "plot", "--json": "json"}
"""The options only ``--evaluate`` reads."""


def refuse_other_modes_options(args: argparse.Namespace) -> None:
    """Refuse an option of the other mode: it was read by nothing, and said nothing
    (``--evaluate ... --out X`` wrote no X; a fit with ``--json`` printed no JSON)."""
    evaluating = bool(args.evaluate)
    wrong = EVALUATE_OPTIONS if not evaluating else FIT_OPTIONS
    given = [flag for flag, attr in wrong.items() if getattr(args, attr) not in (None, False)]
    if not given:
        return
    they = " and ".join(given)
    one = len(given) == 1
    if evaluating:
        raise LearnInputError(
            f"learn snap: {they} {'is an option' if one else 'are options'} of fitting "
            "(learn snap --from SWEEP --out MODEL.json), not of --evaluate, which measures "
            f"MODEL and writes no model: leave out {they}, or leave out --evaluate to fit")
    raise LearnInputError(
        f"learn snap: {they} {'is an option' if one else 'are options'} of --evaluate "
        "(learn snap --evaluate MODEL --from SWEEP), not of fitting, which writes MODEL.json "
        f"and prints no evaluation: give --evaluate MODEL, or leave out {they}")


def cmd_learn_snap(args: argparse.Namespace) -> int:
    """Fit (or, with --evaluate, measure) the snap detector."""
    sweep = Path(args.sweep)
    refuse_other_modes_options(args)
    check_given_sweep(sweep, f"--from {args.sweep}")
    check_plot_path("--plot", args.plot)
    try:
        if args.evaluate:
            refuse_existing(args.plot)
            model = SnapModel.load(Path(args.evaluate))
            # sweep.json read and runs/ listed once, for the figures and both notes
            runs = read_sweep(sweep, model.layout.channels)
            figures, evals = evaluate(model, runs, args.states or DEFAULT_STATES)
            if args.plot:
                plot_statistic(evals, model, Path(args.plot))
                figures["plot"] = args.plot
            print(json.dumps(figures, indent=1) if args.json else evaluation_text(figures))
            other = other_task_note(model, runs)
            for why in [*evaluation_notes(figures, sweep),
                        *([f"note: {other}"] if other is not None else []),
                        *_unrun(runs, f"the figures are of the other {figures['runs']} runs",
                                "evaluate again")]:
                print(why, file=sys.stderr)
            return 0
        if not args.out:
            raise LearnInputError("learn snap: give --out MODEL.json (or --evaluate MODEL)")
        out = Path(args.out)
        refuse_existing(out)
        layout = fit_layout()
        runs = read_sweep(sweep, layout.channels)  # for the model and the note on unrun seeds
        model = learn_from_runs(runs, cov=args.cov or DEFAULT_COV,
                                p=DEFAULT_P if args.p is None else args.p, layout=layout)
        model.save(out)
        print(f"wrote {out}: {model.provenance['snaps']} snaps, cov {model.cov}, "
              f"n {model.layout.n}, c {model.c:.4f} (p {model.p})")
        for why in _unrun(runs, "the model is fitted on the runs there are"):
            print(why, file=sys.stderr)
        snaps = int(model.provenance["snaps"])
        if (note := few_note(snaps, "snaps", f"mu and sigma ({model.layout.n} numbers) are "
                             "fitted", SHIPPED_SNAP_MODEL_SNAPS)) is not None:
            print(note, file=sys.stderr)
        return 0
    except ModelError as e:
        raise LearnInputError(str(e)) from e
    except UnknownStateError as e:
        raise LearnInputError(f"learn snap --states: {e}") from e
    except ValueError as e:
        raise LearnInputError(f"learn snap: {e}") from e


def evaluation_text(figures: dict[str, Any]) -> str:
    """The evaluation in one line; a figure of no snap is ``n/a`` (``--json``: null)."""
    rate, latency = figures["detection_rate"], figures["latency_ms_median"]
    return (f"detection rate {'n/a' if rate is None else rate} ({figures['detected']}/"
            f"{figures['snaps']} snaps), {figures['false_alarms']} false alarm(s) in "
            f"{figures['pushing_minutes']} min watched, "
            + (f"latency median {latency} ms" if latency is not None
               else "no latency (no snap detected)"))


def _unrun(runs: SweepRuns, used: str, again: str = "learn again") -> list[str]:
    """The note on the seeds of the sweep with no run (an interrupted sweep: learned from,
    or measured on, the runs it stored, as ``learn approach`` does), if there are any."""
    return ([unrun_note(runs.folder, len(runs.unrun), runs.asked, used, again)]
            if runs.unrun else [])


def evaluation_notes(figures: dict[str, Any], sweep: Path) -> list[str]:
    """Why a figure of the evaluation is none: no true snap, no tick watched."""
    notes = []
    if figures["snaps"] == 0:
        notes.append(f"note: no run of {sweep} has a true snap (each summary's "
                     "sim_truth.snap_time_s is null: a task without a snap, or runs that "
                     "never snapped), so there is no detection rate; only false alarms are "
                     "counted")
    if figures["watched_ticks"] == 0:
        notes.append(f"note: no run of {sweep} spent a tick in the watched states "
                     f"({', '.join(figures['watched_states'])}), so nothing was tested; "
                     "name the states in which the snap happens with --states")
    return notes


def plot_statistic(evals: list[RunEvaluation], model: SnapModel, path: Path) -> None:
    """The test value around each true snap, with the threshold c^2 (log scale)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(8, 4))
    for e in evals:
        if e.snap_time_s is None or len(e.time_s) == 0:
            continue
        rel = 1000.0 * (e.time_s - e.snap_time_s)
        keep = (rel > -200) & (rel < 200) & np.isfinite(e.d2)
        ax.plot(rel[keep], np.maximum(e.d2[keep], 1e-2), lw=0.6, alpha=0.6)
    ax.axhline(model.c * model.c, color="k", ls="--", label=f"threshold c² = {model.c ** 2:.1f}")
    ax.set_yscale("log")
    ax.set_xlabel("time after the true snap [ms]")
    ax.set_ylabel("(x - mu)' Sigma^-1 (x - mu)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _probability(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not 0.0 < v < 1.0:
        raise argparse.ArgumentTypeError(f"a probability between 0 and 1 (exclusive), not {v}")
    return v


def _state_names(text: str) -> tuple[str, ...]:
    """``--states``: names separated by commas, blanks around each stripped."""
    names = tuple(name.strip() for name in text.split(","))
    if not all(names):
        raise argparse.ArgumentTypeError(f"{text!r} has an empty name; give state names "
                                         "separated by commas, such as push,seat,lift")
    return names


def add_learn_parser(sub: Any) -> Any:
    """Add ``learn`` to the CLI's subcommands with its ``snap`` learner; return the learners'
    subparsers, so another learner (``learn approach``) adds itself with ``add_parser``."""
    learn = sub.add_parser("learn", help="learn models from sweep folders (snap detector, ...)",
                           description="Offline learning from the runs of a sweep folder.")
    learners = learn.add_subparsers(dest="learner", metavar="LEARNER", required=True)
    add_snap_parser(learners)
    return learners


def add_snap_parser(learners: Any) -> None:
    """``learn snap``: fit or evaluate the snap detector."""
    s = add_command(learners, "snap", cmd_learn_snap, "the snap detector: windows of Fz and Mpsi")
    s.add_argument("--from", dest="sweep", required=True, help="a sweep folder made with --traces")
    s.add_argument("--out", help="fitting: the model JSON to write (must not exist)")
    s.add_argument("--cov", choices=COV_KINDS, default=None,
                   help=f"fitting: covariance structure (default {DEFAULT_COV})")
    s.add_argument("--p", type=_probability, default=None,
                   help=f"fitting: wanted detection probability (default {DEFAULT_P})")
    s.add_argument("--evaluate", metavar="MODEL", help="measure MODEL on the sweep's runs")
    s.add_argument("--states", type=_state_names, default=None,
                   help="with --evaluate: states whose ticks are watched (comma separated; "
                   f"default {','.join(DEFAULT_STATES)})")
    s.add_argument("--plot", metavar="PNG", help="with --evaluate: the test value around snaps")
    json_option(s, "the evaluation (with --evaluate)")
