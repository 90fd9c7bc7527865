"""``run --until NAME`` before NAME is written: a placeholder state, for that run only.

The tutorial develops a task one state at a time: run until the state you are about to
write, then write it and go on from the snapshot. The transition to that state is
written first, so its target does not exist yet. For such a run (and only there: ``check``
and a plain ``run`` still report the unknown state), NAME becomes a placeholder that
holds every output; the run pauses as the machine enters it, so it never acts.
"""

from __future__ import annotations

from dsl import model as m
from dsl.control_modes import HoldMode

PENDING = "not written yet: the run pauses on entering it (run --until)"
"""The description of a placeholder state (:func:`is_pending`)."""


def is_pending(task: m.Task, name: str) -> bool:
    """True when ``name`` is a placeholder that :func:`with_pending` added."""
    state = task.states.get(name)
    return state is not None and state.description == PENDING


def targets(task: m.Task) -> set[str]:
    """Every state a transition, timeout or guard of ``task`` goes to."""
    found: set[str] = set()
    for state in task.states.values():
        found |= {t.target for t in state.transitions}
        if state.timeout is not None:
            found.add(state.timeout.target)
        if state.on_failure is not None:
            found.add(state.on_failure)
    return found


def with_pending(task: m.Task, name: str) -> m.Task:
    """``task`` with a placeholder for ``name`` if it is a target not yet written; else
    ``task`` itself (an unknown name that nothing goes to stays an error of ``--until``)."""
    if name in task.states or name in task.final or name not in targets(task):
        return task
    failures = [f for f, kind in task.final.items() if kind == "failure"] or list(task.final)
    if not failures:
        return task
    stub = m.State(description=PENDING,
                   constraints={out: HoldMode() for out in task.outputs},
                   timeout=m.Timeout(after_s=1.0, target=failures[0]))
    return task.model_copy(update={"states": {**task.states, name: stub}})
