"""Measure the grasp estimator over many runs: ``python -m tests.tools.measure_estimator``.

Each run draws the true grasp offset z_u uniform in [-10 mm, 10 mm] (the shipped task's
uncertainty widened with ``task.model_copy``) and starts the estimator from a guess off
the truth by a uniform [-10 mm, 10 mm] (initial std 6 mm, that spread's). It prints, per
run, the truth, the final estimate and its error, and at the end the share of runs whose
final estimate is within ``--within`` of the truth. Runs go over a process pool
(``--workers``, 2 at most on a shared machine).
"""

from __future__ import annotations

import argparse
import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

import dsl
from dsl.model import Task
from dsl.scene_spec import Distribution
from snapfit.episode import build_episode
from snapfit.runner import compile_for_scene, run_episode

ROOT = Path(__file__).resolve().parents[2]
TASK = ROOT / "tasks" / "estop_button.yaml"
Z_U_RANGE_M = 0.010
GUESS_OFF_M = 0.010


def widened(task: Task) -> Task:
    """The task with z_u uniform in +-10 mm."""
    unc = dict(task.scene.uncertainties)
    unc["z_u"] = Distribution(kind="uniform", params_si=(-Z_U_RANGE_M, Z_U_RANGE_M),
                              dims=unc["z_u"].dims)
    scene = task.scene.model_copy(update={"uncertainties": unc})
    return task.model_copy(update={"scene": scene})


def one_run(seed: int) -> dict[str, Any]:
    """One episode: truth from the seed, the guess off it by a seeded uniform offset."""
    task = widened(dsl.load(TASK))
    truth = build_episode(task, seed).sampled["z_u"]
    offset = float(np.random.default_rng([seed, 7]).uniform(-GUESS_OFF_M, GUESS_OFF_M))
    name, est = next(iter(task.estimators.items()))
    est = est.model_copy(update={"initial_m": truth + offset, "initial_std_m": 0.006})
    task = task.model_copy(update={"estimators": {name: est}})
    report = run_episode(compile_for_scene(task), seed)
    value, std = report.result.estimates[name]
    return {"seed": seed, "z_u_true_m": truth, "guess_m": truth + offset, "estimate_m": value,
            "std_m": std, "error_m": value - truth, "status": report.result.status.value}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--first-seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--within", type=float, default=0.5, help="tolerance [mm]")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    seeds = range(a.first_seed, a.first_seed + a.runs)
    with ProcessPoolExecutor(a.workers) as pool:
        rows = list(pool.map(one_run, seeds))
    errors = np.array([r["error_m"] for r in rows]) * 1e3
    inside = int(np.sum(np.abs(errors) <= a.within))
    if a.json:
        print(json.dumps({"runs": len(rows), "within_mm": a.within, "inside": inside,
                          "rows": rows}, indent=2))
        return
    for r in rows:
        print(f"seed {r['seed']:4d}  z_u {r['z_u_true_m'] * 1e3:6.2f} mm  guess "
              f"{r['guess_m'] * 1e3:6.2f}  estimate {r['estimate_m'] * 1e3:6.2f} +- "
              f"{r['std_m'] * 1e3:4.2f}  error {r['error_m'] * 1e3:6.2f} mm  {r['status']}")
    print(f"final estimate within {a.within} mm of the truth in {inside}/{len(rows)} runs; "
          f"error median {np.median(errors):.2f} mm, mean {errors.mean():.2f}, "
          f"p5 {np.percentile(errors, 5):.2f}, p95 {np.percentile(errors, 95):.2f}")


if __name__ == "__main__":
    main()
