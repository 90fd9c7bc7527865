"""One ``assembly-run prepare``: the trials planned round by round, run, tabled, written.

Round 0 starts from S0: Downward ``concept`` times (the measured initial concept: where
Downward from S0 leaves the peg under the task's declared uncertainty, no recipe narrowing
it), each other element ``per_pair`` times. Every later round takes the contact states the
trials so far reached (as the ground truth named them, initial or next) that have a recipe
and have not been prepared yet, and runs each element ``per_pair`` times from each; it ends
when a round reaches nothing new. The goal (S18) is never a start: the tree stops there.
States reached that have no recipe are reported, not prepared.

Seeds: trial ``k`` of element ``e`` (its index in :data:`~snapfit.prepare.elements.ELEMENTS`)
from the recipe of state ``Sn`` has seed ``first_seed + n * 100000 + e * 10000 + k``, so a
trial is reproducible from its row alone, and a larger ``per_pair`` keeps the smaller run's
trials.
"""

from __future__ import annotations

import collections
import contextlib
import time
from collections.abc import Generator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, cast

import dsl
from dsl.errors import Diagnostic, TaskFileError
from runtime.tree_sensing import CHANNELS
from sim import PEG_CONTACT_STATES
from snapfit.prepare.elements import ELEMENTS
from snapfit.prepare.recipes import RECIPES
from snapfit.prepare.tree_runs import INTENDED, TREE_SEED_BASE, TreeRunJob, run_tree
from snapfit.prepare.trial import Trial, TrialJob, run_trial
from snapfit.sweep.cluster import DaskCluster
from snapfit.sweep.pool import LocalPool

GOAL = "S18"
START = "S0"
MAX_PER_PAIR = 10_000
"""Trials per pair the seed scheme has room for."""
NAMES = {s.id: s.name for s in PEG_CONTACT_STATES}


def trial_seed(first_seed: int, state: str, element: str, k: int) -> int:
    """The seed of trial ``k`` of ``element`` from the recipe of ``state`` (module doc)."""
    return first_seed + int(state[1:]) * 100_000 + list(ELEMENTS).index(element) * 10_000 + k


def header_text(path: Path) -> tuple[dsl.Task, str]:
    """The task of ``path`` and its sections before the states, in `.task` syntax: the
    robot, scene, chain, outputs and defaults every generated trial task shares."""
    task = dsl.load(path)
    if task.scene.name != "peg_in_hole":
        raise TaskFileError([Diagnostic(
            f"prepare runs the peg-in-hole task elements; this task's scene is "
            f"'{task.scene.name}'", task.scene.pos, "scene.name")])
    text = dsl.write_task(task)
    return task, text[:text.index("\nstart ") + 1]


@dataclass
class Preparation:
    """The request and, once run, every row and each round's states."""

    file: Path
    per_pair: int
    concept: int
    first_seed: int = 0
    decimate: int = 5
    max_rounds: int = 8
    tree_runs: int = 0
    """Runs of the task's own tree after the rounds (``snapfit.prepare.tree_runs``)."""
    tree_misclassify: float = 0.0
    rows: list[dict[str, Any]] = field(default_factory=list)
    rounds: list[list[str]] = field(default_factory=list)
    wall_s: float = 0.0

    def plan(self, states: list[str]) -> list[Trial]:
        trials = []
        for state in states:
            for el in ELEMENTS:
                n = self.concept if (state, el) == (START, "Downward") else self.per_pair
                trials += [Trial(state, el, trial_seed(self.first_seed, state, el, k))
                           for k in range(n)]
        return trials

    def run(self, backend: LocalPool | DaskCluster, header: str,
            progress: bool = True) -> None:
        """Run the rounds on ``backend`` (module doc)."""
        from tqdm import tqdm

        bar = tqdm(total=0, unit="trial", desc="prepare", disable=not progress,
                   mininterval=0.5, dynamic_ncols=True)
        done: set[str] = set()
        frontier = [START] if self.per_pair else []  # --per-pair 0: the tree runs alone
        t0 = time.perf_counter()
        hits = 0
        try:
            while frontier and len(self.rounds) < self.max_rounds:
                self.rounds.append(frontier)
                done.update(frontier)
                trials = self.plan(frontier)
                job = TrialJob(header, str(self.file), tuple(trials), self.decimate)
                bar.total += len(trials)
                bar.refresh()
                # closing(): on an interruption the pool's queued trials are dropped now,
                # not when the generator happens to be collected.
                results = backend.results(job, list(range(len(trials))), run_trial)
                with contextlib.closing(cast(Generator[dict[str, Any], None, None],
                                             results)):
                    for row in results:
                        self.rows.append(row)
                        hits += row["initial_state"] == row["intended_state"]
                        bar.set_postfix_str(f"round {len(self.rounds)}, on the intended "
                                            f"state {hits}/{len(self.rows)}", refresh=False)
                        bar.update(1)
                frontier = sorted((self.reached() & set(RECIPES)) - done - {GOAL},
                                  key=lambda s: int(s[1:]))
            if self.tree_runs:
                self._run_trees(backend, bar)
        finally:
            bar.close()
        self.wall_s = time.perf_counter() - t0
        self.rows.sort(key=lambda r: (_state_key(r["intended_state"]), r["seed"],
                                      r.get("tree_index", 0),
                                      list(ELEMENTS).index(r["element"])))

    def _run_trees(self, backend: LocalPool | DaskCluster, bar: Any) -> None:
        """The second pass: every element of ``tree_runs`` runs of the file's tree."""
        seeds = tuple(self.first_seed + TREE_SEED_BASE + k for k in range(self.tree_runs))
        job = TreeRunJob(str(self.file), seeds, self.decimate, self.tree_misclassify)
        self.rounds.append([INTENDED])
        bar.total += len(seeds)
        bar.refresh()
        results = backend.results(job, list(range(len(seeds))), run_tree)
        with contextlib.closing(cast(Generator[dict[str, Any], None, None], results)):
            for run in results:
                self.rows += run["rows"]
                bar.set_postfix_str(f"tree runs, {len(self.rows)} rows", refresh=False)
                bar.update(1)

    def reached(self) -> set[str]:
        """Every state a trial so far started in or ended in (the truth's names)."""
        return ({r["next_state"] for r in self.rows}
                | {r["initial_state"] for r in self.rows if r["initial_state"]})

    def dataset_rows(self) -> list[dict[str, Any]]:
        """The rows whose element ran (a prefix that failed leaves nothing to learn from)."""
        return [r for r in self.rows if r["end_reason"] != "not_run"]

    def concept_counts(self) -> dict[str, int]:
        rows = [r for r in self.rows if r["intended_state"] == START
                and r["element"] == "Downward" and r["end_reason"] != "not_run"]
        return dict(collections.Counter(r["next_state"] for r in rows).most_common())

    def transitions(self) -> dict[str, dict[str, dict[str, int]]]:
        """initial state (truth) -> element -> next state -> trials."""
        out: dict[str, dict[str, collections.Counter[str]]] = {}
        for r in self.dataset_rows():
            out.setdefault(str(r["initial_state"]), {}).setdefault(
                r["element"], collections.Counter())[r["next_state"]] += 1
        order = sorted(out, key=_state_key)
        return {s: {e: dict(out[s][e].most_common()) for e in ELEMENTS if e in out[s]}
                for s in order}

    def recipe_check(self) -> dict[str, dict[str, int]]:
        """intended state -> the initial states the truth named -> trials."""
        out: dict[str, collections.Counter[str]] = {}
        for r in self.rows:
            out.setdefault(r["intended_state"], collections.Counter())[
                str(r["initial_state"] or "not_run")] += 1
        return {s: dict(out[s].most_common()) for s in sorted(out, key=_state_key)}

    def header(self, task: dsl.Task, sample_period_s: float) -> dict[str, Any]:
        reached = sorted(self.reached(), key=_state_key)
        return {
            "task": task.task, "file": str(self.file),
            "elements": list(ELEMENTS),
            "channels": list(CHANNELS),
            "sample_period_s": sample_period_s,
            "per_pair": self.per_pair, "concept_trials": self.concept,
            "first_seed": self.first_seed,
            "seed_rule": "first_seed + n * 100000 + e * 10000 + k (state Sn, element index e, "
                         "trial k)",
            **({"initial_concept": {"from": START, "element": "Downward",
                                    "trials": sum(self.concept_counts().values()),
                                    "next_states": self.concept_counts()}}
               if self.concept_counts() else {}),
            "prepared_states": [s for rnd in self.rounds for s in rnd if s in RECIPES],
            "reached_states": reached,
            "reached_without_recipe": [s for s in reached if s not in RECIPES and s != GOAL],
            "element_definitions": {e.name: {"description": e.description,
                                             "constraints": list(e.constraints),
                                             "stops": {s.reason: s.condition for s in e.stops},
                                             "timeout_s": e.timeout_s}
                                    for e in ELEMENTS.values()},
            "tree_runs": self.tree_runs, "tree_misclassify": self.tree_misclassify,
            "recipes": {s: {"approach_y_mm": RECIPES[s].approach_y_mm,
                            "approach_theta_deg": RECIPES[s].approach_theta_deg,
                            "part": dict(RECIPES[s].part), "then": list(RECIPES[s].then)}
                        for rnd in self.rounds for s in rnd if s in RECIPES},
        }


def _state_key(s: str) -> tuple[int, str]:
    return (int(s[1:]), s) if s[1:].isdigit() else (10**6, s)
