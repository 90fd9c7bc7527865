"""Trials as the tree meets them: every element of seeded runs of a task's own tree.

A recipe brings the peg into a contact state by one pose (a tilt, a narrowed part offset);
a tree reaches the same state by other elements, in other poses within it, and an
element's outcome there differs from every recipe trial of it (docs/peg_tree.md: 388 of
500 runs re-planned on the first shipped model). So the second pass of a preparation runs
the task's designed tree itself (``prepare --tree-runs N``): a full run from above the
hole under the declared uncertainty, the tree choosing each element from its labels and
re-planning as at run time, and every element it runs becomes a dataset row, with the
ground truth read on entering the element and after its settle (the same two readings a
recipe trial makes). The rows are on the distribution of start poses the tree itself
produces; the goal S18 is a start too where the tree ran on after inserting.

``misclassify``: a share of the labels is swapped as ``--misclassify`` does, so the runs
also walk the recovery paths a wrong label leads to.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import dsl
from dsl.tree_lowering import element_of
from runtime.run_options import RunOptions
from runtime.run_result import Status
from runtime.trace import StateVisit
from sim import PegTruth
from snapfit.episode import build_episode
from snapfit.prepare.elements import ELEMENTS, UnknownElementError, end_reason
from snapfit.prepare.trial import channel_series
from snapfit.runner import compile_for_scene, run_episode
from solver.compile import CompiledTask

TREE_SEED_BASE = 5_000_000
"""Tree run k has seed ``first_seed + TREE_SEED_BASE + k``: above every recipe trial's
seed (state S22's trials end below 2,300,000)."""
INTENDED = "tree"
"""The ``intended_state`` of a tree run's rows: no recipe aimed at a state."""


@dataclass(frozen=True)
class TreeRunJob:
    """Seeded runs of the task file ``file`` (its tree and its observation model)."""

    file: str
    seeds: tuple[int, ...]
    decimate: int = 5
    misclassify: float = 0.0


@functools.lru_cache(maxsize=4)
def _compiled(file: str) -> CompiledTask:
    return compile_for_scene(dsl.load(file))


def run_tree(job: TreeRunJob, index: int) -> dict[str, Any]:
    """Run the tree on seed ``job.seeds[index]``: ``{"rows": [...]}``, one dataset row per
    element it ran (a dict, as the pools return one per job index)."""
    seed = job.seeds[index]
    compiled = _compiled(job.file)
    episode = build_episode(compiled.task, seed)
    truth = episode.truth
    assert isinstance(truth, PegTruth)
    reads: list[tuple[str, list[str]]] = []
    """The truth on entering the first element, then at the end of every settle (the next
    state of one element and the initial state of the next)."""

    def on_transition(visit: StateVisit, next_state: str) -> None:
        entering = element_of(next_state)
        leaving = element_of(visit.name)
        if (entering is not None and not entering[1]) or (leaving is not None and leaving[1]):
            snap = truth.snapshot()
            reads.append((snap.state.id, sorted(f"{a}-{b}" for a, b in snap.pairs)))

    report = run_episode(compiled, seed, RunOptions(on_transition=on_transition),
                         episode=episode, misclassify=job.misclassify)
    result = report.result
    sampled = {k: round(v, 7) for k, v in sorted(report.sampled.items())}
    rows: list[dict[str, Any]] = []
    visits = [v for v in result.states if (w := element_of(v.name)) is not None and not w[1]]
    for i, visit in enumerate(visits):
        element = element_of(visit.name)
        assert element is not None
        aborted = (result.status is Status.ABORTED and result.abort is not None
                   and result.abort.state == visit.name)
        # Element i starts at read i and ends at read i + 1 (an abort or an element's
        # timeout ends the run without it).
        if i + 1 >= len(reads) and not aborted:
            break
        nxt = ("aborted", []) if aborted else reads[i + 1]
        rows.append({
            "element": element[0], "seed": seed, "intended_state": INTENDED,
            "initial_state": reads[i][0], "next_state": nxt[0],
            "initial_pairs": reads[i][1], "next_pairs": nxt[1],
            "sampled_uncertainties": sampled, "status": result.status.value,
            "end_reason": f"abort:{result.abort.limit}" if aborted and result.abort
            else _reason(element[0], visit),
            "series": channel_series(result.trace, visit.t_start_s, visit.t_end_s,
                                     job.decimate),
            "duration_s": round(visit.t_end_s - visit.t_start_s, 6),
            "tree_index": i})
    return {"rows": rows}


def _reason(element: str, visit: StateVisit) -> str:
    """The recipe trials' end reason (``step``, ``Fz``, ..., ``timeout``) of the visit."""
    try:
        return end_reason(ELEMENTS[element], visit.exit)
    except (KeyError, UnknownElementError):
        return str(visit.element_end)
