"""``assembly-run bench``: what a control tick costs, with a reference measured in the same run.

Absolute times on a shared 2-core machine drift by up to 2x within minutes
(docs/architecture.md, "Measuring the tick"), so beside the absolute median and p99 of the
tick this reports the tick as a ratio to an interleaved ``mj_step`` reference (blocks ABAB,
at least 7 pairs), which holds to about 1 %.

- ``tick_us_median`` / ``tick_us_p99``: the controller and the conditions of every tick of
  a whole e-stop run (physics excluded: the fused CasADi tick, detectors, guards,
  transitions, command and trace row; the simulated robot writes its readings into the
  tick's inputs at its step, ``runtime.robot.WritesReadings``, so that copy is the
  robot's: a robot read by copies pays them in the tick).
- ``realtime_factor``: simulated time over wall time of that run, controller in the loop.
- ``run_period_us_mean``: wall time of one control period of that run [us], split into
  ``run_mjstep_us_mean`` (MuJoCo's own timer of ``mj_step``, every physics step of the
  period), ``run_tick_us_mean`` (the tick, as timed above) and ``run_rest_us_mean`` (the
  robot's Python around ``mj_step``: servo references, sensor model, readings, truth
  probes). ``realtime_factor`` is the control period over ``run_period_us_mean``, so
  these say which part keeps it where it is on this machine.
- ``realtime_factor_cpu``: simulated time over the CPU time the run's thread got. The same
  run; on an idle core it equals ``realtime_factor``, on a shared machine the wall clock also
  counts the time other processes held the core (``load_average_1min`` says how busy it
  was), so this one tells what the code costs.
- ``compile_s``: parse, validate and compile of the task file (median of repeats, the
  native tick found in its cache); ``compile_cold_s``: the same into an empty cache, C
  compiler included (the first run of a task on a machine).
- ``tick_over_mjstep``: median over pairs of (tick block median / mj_step block median).
"""

from __future__ import annotations

import os
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

import dsl
from runtime.executor import Executor
from runtime.run_options import RunOptions
from runtime.run_result import Status
from snapfit.episode import build_episode
from snapfit.runner import compile_for_scene

PAIRS = 9
BLOCK = 300


def _compile_time(path: Path, repeats: int) -> tuple[float, float]:
    load_s, total_s = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        task = dsl.load(path)
        dsl.check(task)
        t1 = time.perf_counter()
        compile_for_scene(task)
        t2 = time.perf_counter()
        load_s.append(t1 - t0)
        total_s.append(t2 - t0)
    return statistics.median(load_s), statistics.median(total_s)


def _cold_codegen_s(path: Path) -> float:
    """Compile once into an empty cache: the first-run cost of building the native tick."""
    old = os.environ.get("SNAPFIT_CACHE")
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["SNAPFIT_CACHE"] = tmp
        try:
            t0 = time.perf_counter()
            compile_for_scene(dsl.load(path))
            return time.perf_counter() - t0
        finally:
            if old is None:
                del os.environ["SNAPFIT_CACHE"]
            else:
                os.environ["SNAPFIT_CACHE"] = old


def bench(path: Path, seed: int = 0, repeats: int = 5) -> dict[str, Any]:
    """Measure the figures above on the task file at ``path``."""
    cold_s = _cold_codegen_s(path)
    load_s, compile_s = _compile_time(path, repeats)
    task = dsl.load(path)
    compiled = compile_for_scene(task)
    ep = build_episode(task, seed)
    ex = Executor(compiled, ep.robot, RunOptions(timed=True))
    ex.setup()
    ex.initialise()
    step_timer = ep.sim.data.timer[int(mujoco.mjtTimer.mjTIMER_STEP)]
    step0_s = float(step_timer.duration)  # MuJoCo's timers count in seconds
    t0 = time.perf_counter()
    c0 = time.thread_time()
    running = Status.RUNNING  # an Enum member through its class costs ~0.25 us a lookup
    while ex.update() is running:
        pass
    wall = time.perf_counter() - t0
    cpu = time.thread_time() - c0
    mjstep_s = float(step_timer.duration) - step0_s
    result = ex.terminate()
    assert result.tick_s is not None
    ticks_us = result.tick_s * 1e6
    periods = max(int(ticks_us.size), 1)
    period_us = 1e6 * wall / periods
    mjstep_us = 1e6 * mjstep_s / periods
    tick_us = float(ticks_us.mean())

    # Interleaved reference: the same tick body (no physics) vs mj_step on a copy of the
    # episode's physics, frozen in the state the run ended in.
    ref_data = mujoco.MjData(ep.sim.model)
    mujoco.mj_copyData(ref_data, ep.sim.model, ep.sim.data)
    ratios, tick_blocks, step_blocks = [], [], []
    probe = build_episode(task, seed)
    ex2 = Executor(compiled, probe.robot, RunOptions(timed=True))
    ex2.setup()
    ex2.initialise()
    for _ in range(PAIRS):
        a = np.empty(BLOCK)
        for i in range(BLOCK):
            s = time.perf_counter()
            ex2.controller_tick()
            a[i] = time.perf_counter() - s
        b = np.empty(BLOCK)
        for i in range(BLOCK):
            s = time.perf_counter()
            mujoco.mj_step(ep.sim.model, ref_data)
            b[i] = time.perf_counter() - s
        ta, tb = float(np.median(a)), float(np.median(b))
        tick_blocks.append(ta)
        step_blocks.append(tb)
        ratios.append(ta / tb)
    return {
        "task": str(path),
        "seed": seed,
        "ticks": int(ticks_us.size),
        "tick_us_median": round(float(np.median(ticks_us)), 2),
        "tick_us_p99": round(float(np.percentile(ticks_us, 99)), 2),
        "realtime_factor": round(result.cycle_time_s / wall, 2),
        "run_period_us_mean": round(period_us, 2),
        "run_mjstep_us_mean": round(mjstep_us, 2),
        "run_tick_us_mean": round(tick_us, 2),
        "run_rest_us_mean": round(period_us - mjstep_us - tick_us, 2),
        "realtime_factor_cpu": round(result.cycle_time_s / cpu, 2),
        "load_average_1min": round(os.getloadavg()[0], 2),
        "run_success": result.success,
        "compile_s": round(compile_s, 4),
        "compile_cold_s": round(cold_s, 4),
        "tick_backend": compiled.tick.backend_note,
        "load_check_s": round(load_s, 4),
        "tick_over_mjstep": round(statistics.median(ratios), 3),
        "reference_tick_us_median": round(1e6 * statistics.median(tick_blocks), 2),
        "reference_mjstep_us_median": round(1e6 * statistics.median(step_blocks), 2),
        "pairs": PAIRS,
        "block": BLOCK,
    }
