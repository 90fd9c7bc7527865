"""One preparatory trial, as a worker runs it (a local process or a Dask worker alike).

A trial is one seeded episode of a generated task: the task file's robot, scene, chain and
outputs, then the recipe's prefix and the element under trial (:mod:`snapfit.prepare.recipes`).
The ground truth is read twice, apart from the robot: when the element's state is entered
(the ``initial_state``: the state the recipe really reached, which may not be the intended
one) and at the end, after the rest that follows the element (the ``next_state``). The
series are what the robot senses over the element: the filtered wrist wrench mapped onto
the outputs (``Fy``, ``Fz``, ``Mtheta``, the signals the conditions read), every
``decimate``-th control tick counted back from the tick that ended the element (the last
sample is the one a stop fired on).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import dsl
from dsl.model import Task
from dsl.observation_model import element_samples
from runtime.run_options import RunOptions
from runtime.run_result import Status
from runtime.trace import Trace
from runtime.tree_sensing import CHANNELS, POSITION_CHANNELS, channel_column
from sim import PegTruth
from snapfit.episode import build_episode
from snapfit.prepare.elements import ELEMENTS, end_reason
from snapfit.prepare.recipes import RECIPES, TRIAL_STATE, states_text
from snapfit.runner import compile_for_scene, run_episode
from snapfit.sweep.vary import apply_vary, parse_vary
from solver.compile import CompiledTask

SERIES_DIGITS = 4
"""Decimals kept of each force sample [N, N m]: 0.1 mN, under the sensor's 0.05 N noise."""
POSITION_DIGITS = 7
"""Decimals kept of each position sample [m]: 0.1 um."""


def channel_series(trace: Trace, t_start_s: float, t_end_s: float,
                   decimate: int) -> dict[str, list[float]]:
    """Every channel (:data:`runtime.tree_sensing.CHANNELS`) of an element's sensed series, by the
    one sampling rule the runtime's tree router classifies by (``element_samples``)."""
    time_s = trace.column("time_s")
    return {c: [round(float(v), POSITION_DIGITS if c in POSITION_CHANNELS else SERIES_DIGITS)
                for v in element_samples(time_s, trace.column(channel_column(c)), t_start_s,
                                         t_end_s, decimate)]
            for c in CHANNELS}


@dataclass(frozen=True)
class Trial:
    """One trial: from the recipe of ``intended_state``, run ``element`` with ``seed``."""

    intended_state: str
    element: str
    seed: int


@dataclass(frozen=True)
class TrialJob:
    """What every trial of a preparation shares: the task's header text (robot, scene,
    chain, outputs, defaults, in `.task` syntax), the file it came from, the trials and the
    decimation of the series."""

    header: str
    file: str
    trials: tuple[Trial, ...]
    decimate: int = 1

    def task(self, intended_state: str, element: str) -> Task:
        """The generated task of one (recipe, element) pair, with the recipe's part pose."""
        recipe = RECIPES[intended_state]
        task = dsl.load_text(self.header + "\n" + states_text(recipe, element), self.file,
                             "task")
        return apply_vary(task, parse_vary([f"{k}={v}" for k, v in recipe.part], task))


@functools.lru_cache(maxsize=128)
def _compiled(job_header: str, file: str, intended_state: str, element: str) -> CompiledTask:
    """Each pair's task compiled once per worker process."""
    return compile_for_scene(TrialJob(job_header, file, ()).task(intended_state, element))


def run_trial(job: TrialJob, index: int) -> dict[str, Any]:
    """Run trial ``index`` of ``job``; return its dataset row (or, when the element never
    ran, a row with ``end_reason`` ``not_run`` and no series, which the dataset leaves out)."""
    trial = job.trials[index]
    compiled = _compiled(job.header, job.file, trial.intended_state, trial.element)
    episode = build_episode(compiled.task, trial.seed)
    truth = episode.truth
    assert isinstance(truth, PegTruth)  # header_text refused any other scene
    initial: dict[str, Any] = {}

    def on_transition(_visit: object, next_state: str) -> None:
        if next_state == TRIAL_STATE:
            snap = truth.snapshot()
            initial.update(state=snap.state.id,
                           pairs=sorted(f"{a}-{b}" for a, b in snap.pairs))

    report = run_episode(compiled, trial.seed, RunOptions(on_transition=on_transition),
                         episode=episode)
    result = report.result
    row: dict[str, Any] = {
        "element": trial.element, "seed": trial.seed,
        "intended_state": trial.intended_state,
        "initial_state": initial.get("state"),
        "next_state": report.sim_truth["contact_state"],
        "initial_pairs": initial.get("pairs"),
        "next_pairs": report.sim_truth["contact_pairs"],
        "sampled_uncertainties": {k: round(v, 7) for k, v in sorted(report.sampled.items())},
        "status": result.status.value,
    }
    visits = [v for v in result.states if v.name == TRIAL_STATE]
    if not visits:
        row.update(end_reason="not_run", series={c: [] for c in CHANNELS}, duration_s=0.0,
                   why=result.reason)
        return row
    visit = visits[0]
    if result.status is Status.ABORTED and result.abort is not None \
            and result.abort.state == TRIAL_STATE:
        reason = f"abort:{result.abort.limit}"
    else:
        reason = end_reason(ELEMENTS[trial.element], visit.exit)
    series = channel_series(result.trace, visit.t_start_s, visit.t_end_s, job.decimate)
    row.update(end_reason=reason, series=series,
               duration_s=round(visit.t_end_s - visit.t_start_s, 6))
    return row
