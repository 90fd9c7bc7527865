"""The figures of a sweep, computed from its runs' summaries (``report.json``'s content).

The verdict is the runtime's ``success``. The truth is the simulator's
``sim_truth.goal_reached``: in the e-stop scene the switch is both seated and snapped, in
the peg-in-hole scene the peg is inserted. A verdict *agrees with the truth* when
``success == goal_reached``: a success on a finished assembly, or a failure on one that is
not. A success where the goal is not reached is the dangerous disagreement (a wedged switch
reported as done).
"""

from __future__ import annotations

import statistics
from collections import Counter
from typing import Any

import numpy as np

from snapfit.report import truth_words

REPORT_FORMAT = "snapfit-sweep-report"
REPORT_VERSION = 1


def assembled(summary: dict[str, Any]) -> bool:
    """The truth: the scene's goal is reached at the end of the run (``goal_reached``)."""
    return bool(summary["sim_truth"]["goal_reached"])


def verdict_agrees(summary: dict[str, Any]) -> bool:
    """The runtime's verdict says what the truth says (see the module docstring)."""
    return bool(summary["success"]) == assembled(summary)


def true_peaks(summaries: list[dict[str, Any]], key: str) -> list[float]:
    """``sim_truth[key]`` of each run that measured it (a run that measured none says
    null; learn.run_summary refuses anything else)."""
    return [float(s["sim_truth"][key]) for s in summaries
            if s["sim_truth"].get(key) is not None]


def failure_reason(summary: dict[str, Any]) -> str:
    """What ended a failed run, without the per-run numbers that would split the count."""
    abort = summary.get("abort")
    if abort:
        return f"safety stop: {abort['limit']} in '{abort['state']}'"
    return str(summary["reason"])


def state_times_s(summary: dict[str, Any]) -> dict[str, float]:
    """Time spent in each state of one run [s] (summed if a state was visited twice)."""
    out: dict[str, float] = {}
    for v in summary["states"]:
        out[v["name"]] = out.get(v["name"], 0.0) + v["t_end_s"] - v["t_start_s"]
    return {k: round(v, 6) for k, v in out.items()}


def state_exits(runs: list[dict[str, Any]]) -> dict[str, dict[str, int]]:
    """How often each state was left by each exit over ``runs`` (the visit's ``exit``: the
    condition that fired, ``timeout 2 s``, ``final``, ``safety stop: max_force``, ...).
    Every visit counts, so a state re-tried in a loop counts once per visit. States in the
    order the runs (as given) first entered them; exits most frequent first, a tie in the
    order first taken."""
    out: dict[str, Counter[str]] = {}
    for s in runs:
        for v in s["states"]:
            out.setdefault(v["name"], Counter())[str(v["exit"])] += 1
    return {name: dict(c.most_common()) for name, c in out.items()}


def row_of(summary: dict[str, Any]) -> dict[str, Any]:
    """One seed's line in ``report.json``'s ``rows``."""
    t = summary["sim_truth"]
    return {
        "seed": summary["seed"],
        "success": summary["success"],
        "status": summary["status"],
        "reason": summary["reason"],
        "cycle_time_s": summary["cycle_time_s"],
        "peak_force_n": summary["peak_force_n"],
        "peak_torque_nm": summary["peak_torque_nm"],
        "peak_contact_force_n": t.get("peak_contact_force_n"),
        "peak_point_contact_force_n": t.get("peak_point_contact_force_n"),
        "goal_reached": t["goal_reached"],
        "truth": truth_words(t),
        "verdict_agrees_with_truth": verdict_agrees(summary),
        "state_time_s": state_times_s(summary),
        "sampled_uncertainties": summary["sampled_uncertainties"],
        "wall_s": summary.get("wall_s"),
    }


def wilson_ci95(successes: int, runs: int) -> tuple[float, float]:
    """The 95 % Wilson score interval of a success rate (scipy's ``binomtest``)."""
    from scipy.stats import binomtest  # here: scipy.stats costs every command ~0.7 s

    ci = binomtest(successes, runs).proportion_ci(confidence_level=0.95, method="wilson")
    return round(float(ci.low), 4), round(float(ci.high), 4)


def _stat(values: list[float], q: float | None, ndigits: int) -> float | None:
    if not values:
        return None
    v = statistics.median(values) if q is None else float(np.percentile(values, q))
    return round(v, ndigits)


def confusion(summaries: list[dict[str, Any]]) -> dict[str, dict[str, int]]:
    """Counts of verdict (``success``/``failure``) x truth (``assembled``/``not_assembled``)."""
    out = {v: {"assembled": 0, "not_assembled": 0} for v in ("success", "failure")}
    for s in summaries:
        out["success" if s["success"] else "failure"][
            "assembled" if assembled(s) else "not_assembled"] += 1
    return out


def outcome_figures(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """The verdicts and the truth of ``runs``: how many succeeded (with the rate and its
    Wilson interval), were assembled, and agree with the truth (and which do not)."""
    n = len(runs)
    ok = sum(bool(s["success"]) for s in runs)
    disagree = [int(s["seed"]) for s in runs if not verdict_agrees(s)]
    lo, hi = wilson_ci95(ok, n) if n else (0.0, 1.0)
    return {
        "runs": n,
        "success": ok,
        "success_rate": round(ok / n, 4) if n else None,
        "success_ci95": [lo, hi],
        "truth_assembled": sum(assembled(s) for s in runs),
        "verdict_agrees_with_truth": n - len(disagree),
        "disagreeing_seeds": disagree,
        "confusion": confusion(runs),
    }


def cycle_time_figures(runs: list[dict[str, Any]]) -> dict[str, float | None]:
    """The cycle time's median, p95 and max [s] over the successful runs: a failed run's
    time says when it gave up, not how long an assembly takes (None: none succeeded)."""
    cycles = [float(s["cycle_time_s"]) for s in runs if s["success"]]
    return {
        "cycle_time_s_median": _stat(cycles, None, 3),
        "cycle_time_s_p95": _stat(cycles, 95, 3),
        "cycle_time_s_max": round(max(cycles), 3) if cycles else None,
    }


def peak_figures(runs: list[dict[str, Any]]) -> dict[str, float | None]:
    """The peak filtered wrist force [N] and torque [N m] the runtime saw, and the true
    contact forces [N] (net, and of one contact point) over ``runs`` (None: none measured;
    a summary without ``peak_torque_nm``, which ``learn.run_summary`` allows, has none)."""
    forces = [float(s["peak_force_n"]) for s in runs]
    torques = [float(s["peak_torque_nm"]) for s in runs if "peak_torque_nm" in s]
    contact = true_peaks(runs, "peak_contact_force_n")
    point = true_peaks(runs, "peak_point_contact_force_n")
    return {
        "peak_force_n_median": _stat(forces, None, 2),
        "peak_force_n_max": round(max(forces), 2) if forces else None,
        "peak_torque_nm_max": round(max(torques), 4) if torques else None,
        "peak_contact_force_n_median": _stat(contact, None, 2),
        "peak_contact_force_n_max": round(max(contact), 2) if contact else None,
        "peak_point_contact_force_n_median": _stat(point, None, 2),
        "peak_point_contact_force_n_max": round(max(point), 2) if point else None,
    }


def figures(summaries: list[dict[str, Any]]) -> dict[str, Any]:
    """The aggregate figures of ``summaries`` (one per seed, any order)."""
    runs = sorted(summaries, key=lambda s: int(s["seed"]))
    per_state: dict[str, list[float]] = {}
    for s in runs:
        for name, dt in state_times_s(s).items():
            per_state.setdefault(name, []).append(dt)
    failures = Counter(failure_reason(s) for s in runs if not s["success"])
    # A task sequence tree (runtime.tree): how many elements each run took.
    trees = [s["tree"] for s in runs if isinstance(s.get("tree"), dict)]
    tree_figures = {"tree_elements_mean": round(statistics.fmean(
        int(t["n_elements"]) for t in trees), 3)} if trees else {}
    return {
        **outcome_figures(runs),
        **cycle_time_figures(runs),
        **peak_figures(runs),
        # Mean over the runs that entered the state [s].
        "state_time_s_mean": {k: round(statistics.fmean(v), 4) for k, v in per_state.items()},
        "state_exits": state_exits(runs),
        "failure_reasons": dict(failures.most_common()),
        **tree_figures,
        "rows": [row_of(s) for s in runs],
    }
