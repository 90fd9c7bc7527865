"""``assembly-run compare SWEEP_A SWEEP_B``: two sweeps side by side, and their timelines."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from dsl.json_files import JsonFileError, finite, read_json_file
from learn.errors import SweepManifestError
from learn.run_summary import summary_problem
from learn.sweep_manifest import read_manifest, resume_command
from snapfit.errors import EXIT_OK, UsageError
from snapfit.outdir import check_plot_path, refuse_existing
from snapfit.subcommand import add_command, json_option
from snapfit.sweep.figures import cycle_time_figures, outcome_figures, peak_figures, state_exits
from snapfit.sweep.given_folder import check_given_sweep
from snapfit.sweep.report_md import exit_counts


def add_parser(sub: argparse._SubParsersAction) -> None:
    c = add_command(sub, "compare", cmd_compare,
                    "two sweeps side by side, with their mean state timelines")
    c.add_argument("sweep_a")
    c.add_argument("sweep_b")
    c.add_argument("--png", default=None, help="timeline figure (default: none)")
    json_option(c, "the comparison")


def _summaries(folder: Path) -> list[dict[str, Any]]:
    check_given_sweep(folder, str(folder))
    runs = folder / "runs"
    if not runs.is_dir():
        raise UsageError(f"{folder}: not a sweep folder (no runs/)")
    out = []
    for p in sorted(runs.glob("*/summary.json")):
        try:
            data = read_json_file(p, "a run summary")
        except JsonFileError as e:
            raise UsageError(f"{p}: {e}") from None
        if (problem := summary_problem(data)) is not None:
            raise UsageError(f"{p}: not a run summary as a sweep writes it ({problem})")
        out.append(data)
    if not out:
        raise UsageError(f"{folder}: no run summaries")
    return out


COMPARED = ("runs", "success", "verdict_agrees_with_truth", "cycle_time_s_median",
            "cycle_time_s_p95", "peak_force_n_max", "peak_contact_force_n_max",
            "peak_contact_force_n_median")
"""The figures of a sweep's report that compare puts side by side, in the table's order."""


def figures(summaries: list[dict[str, Any]]) -> dict[str, Any]:
    """The side-by-side figures of one sweep, from its run summaries: those of its report
    (:mod:`snapfit.sweep.figures`, rounded as there; None where no run gives one, as a
    cycle time when none succeeded)."""
    every = {**outcome_figures(summaries), **cycle_time_figures(summaries),
             **peak_figures(summaries)}
    return {key: every[key] for key in COMPARED}


def mean_timeline(summaries: list[dict[str, Any]]) -> list[tuple[str, float, float]]:
    """(state, mean start [s], mean duration [s]) in order of first entry."""
    starts: dict[str, list[float]] = {}
    durs: dict[str, list[float]] = {}
    for s in summaries:
        for st in s["states"]:
            starts.setdefault(st["name"], []).append(st["t_start_s"])
            durs.setdefault(st["name"], []).append(st["t_end_s"] - st["t_start_s"])
    rows = [(n, float(np.mean(starts[n])), float(np.mean(durs[n]))) for n in starts]
    return sorted(rows, key=lambda r: r[1])


def exits_differ(a: dict[str, dict[str, int]], b: dict[str, dict[str, int]]) -> list[str]:
    """The states (of ``state_exits`` ``a`` and ``b``, in order of first entry) whose exits
    took other shares of their visits in the two sweeps, or that one of them never
    entered: sweeps of other sizes, or a re-try that adds visits, differ in counts alone."""
    def differ(ca: dict[str, int], cb: dict[str, int]) -> bool:
        na, nb = sum(ca.values()), sum(cb.values())
        return not (na and nb) or any(ca.get(e, 0) * nb != cb.get(e, 0) * na
                                      for e in {*ca, *cb})
    return [k for k in dict.fromkeys([*a, *b]) if differ(a.get(k, {}), b.get(k, {}))]


def _plot(a: list[tuple[str, float, float]], b: list[tuple[str, float, float]],
          names: tuple[str, str], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # One colour per state name, the same in both panels, so equal states line up by eye.
    colour = {n: f"C{i % 10}" for i, n in enumerate(dict.fromkeys(r[0] for r in a + b))}
    fig, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for ax, rows, name in zip(axes, (a, b), names, strict=True):
        for i, (state, start, dur) in enumerate(rows):
            ax.barh(i, dur, left=start, color=colour[state])
        ax.set_yticks(range(len(rows)), [r[0] for r in rows], fontsize=7)
        ax.invert_yaxis()
        ax.set_title(name, fontsize=9)
    axes[-1].set_xlabel("time [s] (mean start and duration per state)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _pairing_note(sa: list[dict[str, Any]], sb: list[dict[str, Any]]) -> str | None:
    """A ``note:`` when the two sweeps are not one pair (other seeds: other boxes and
    grasps, so the ratios mix the designs with the draws), else None."""
    seeds_a, seeds_b = {s.get("seed") for s in sa}, {s.get("seed") for s in sb}
    if seeds_a == seeds_b:
        return None
    shared = len(seeds_a & seeds_b)
    return (f"note: the sweeps ran other seeds ({len(seeds_a)} and {len(seeds_b)}, {shared} "
            "in common): each seed draws its own box pose and grasp, so the ratios mix the "
            "two designs with the draws; a pair of sweeps of the same seeds compares them")


def _task_note(sa: list[dict[str, Any]], sb: list[dict[str, Any]]) -> str | None:
    """A ``note:`` when the two sweeps ran other tasks (their summaries' ``task``): the
    figures are of other assemblies, so the ratios compare no two designs of one."""
    tasks_a, tasks_b = ({str(s["task"]) for s in runs if "task" in s} for runs in (sa, sb))
    if not tasks_a or not tasks_b or tasks_a == tasks_b:
        return None
    return (f"note: the sweeps are of other tasks ({', '.join(sorted(tasks_a))} and "
            f"{', '.join(sorted(tasks_b))}): their figures are of other assemblies, so the "
            "ratios compare no two designs of one task")


def _unfinished_note(label: str, folder: Path, runs: list[dict[str, Any]]) -> str | None:
    """A ``note:`` when the sweep in ``folder`` has seeds of its manifest with no summary
    yet (stopped, or still running): its figures are of the runs so far. None when it is
    finished, or has no manifest that can be read (a folder of summaries alone)."""
    try:
        seeds = read_manifest(folder).seeds
    except SweepManifestError:
        return None
    done = len({s.get("seed") for s in runs} & set(seeds))
    if done >= len(seeds):
        return None
    return (f"note: {label} is unfinished: {done} of its {len(seeds)} seeds have a summary, "
            f"so its figures are of those {done} (go on with: {resume_command(folder)})")


def _notes(a: Path, sa: list[dict[str, Any]], b: Path, sb: list[dict[str, Any]]
           ) -> list[str]:
    """What makes the two sweeps' figures other than a pair of finished sweeps of one task
    and the same seeds: a ``note:`` line each (stderr)."""
    found = [_unfinished_note("A", a, sa), _unfinished_note("B", b, sb),
             _task_note(sa, sb), _pairing_note(sa, sb)]
    return [n for n in found if n is not None]


def _seed(summary: dict[str, Any]) -> int:
    return int(summary["seed"])


def cmd_compare(args: argparse.Namespace) -> int:
    """Print success, verdict agreement, cycle time median and p95, peak filtered and
    true contact force of two sweeps side by side (and the ratios), then each state whose
    exits differ (:func:`exits_differ`) with both sweeps' counts, and draw the mean state
    timelines of both (a bar per state: mean start, mean duration) into a PNG."""
    a, b = Path(args.sweep_a), Path(args.sweep_b)
    check_plot_path("--png", args.png)
    sa, sb = _summaries(a), _summaries(b)
    fa, fb = figures(sa), figures(sb)
    if args.png:
        png = Path(args.png)
        refuse_existing(png)
        _plot(mean_timeline(sa), mean_timeline(sb), (a.name, b.name), png)
    notes = _notes(a, sa, b, sb)
    ea, eb = state_exits(sorted(sa, key=_seed)), state_exits(sorted(sb, key=_seed))
    differ = exits_differ(ea, eb)
    if args.json:
        print(json.dumps(finite({"a": str(a), "b": str(b), "figures_a": fa, "figures_b": fb,
                                 "timeline_a": mean_timeline(sa),
                                 "timeline_b": mean_timeline(sb), "notes": notes,
                                 "state_exits_a": ea, "state_exits_b": eb,
                                 "exits_differ": differ}), indent=2))
        return EXIT_OK
    print(f"A: {a}\nB: {b}")
    for note in notes:
        print(note, file=sys.stderr)
    print(f"{'':<28}{'A':>14}{'B':>14}{'B/A':>8}")
    for key in fa:
        va, vb = _shown(fa[key]), _shown(fb[key])
        ratio = vb / va if va else math.nan
        print(f"{key:<28}{va:>14.4g}{vb:>14.4g}{ratio:>8.3f}")
    if differ:
        print("states whose exits differ (each exit and how often it was taken):")
    for k in differ:
        print(f"  {k}: A {exit_counts(ea[k]) if k in ea else 'not entered'}; "
              f"B {exit_counts(eb[k]) if k in eb else 'not entered'}")
    return EXIT_OK


def _shown(value: float | None) -> float:
    """A figure as the table prints it: NaN (``nan``) where the sweep has none."""
    return math.nan if value is None else float(value)
