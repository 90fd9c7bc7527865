"""A task with a tree -> plain states the solver compiles and the executor runs.

The tree (``dsl.trees``) is run by the state machine's own executor: each task element
gets two states, ``tree:ELEMENT`` (it runs the element, ``dsl.elements``) and
``tree:ELEMENT:settle`` (it holds every output still for ``SETTLE_S``, so the next element
starts from the contacts the peg settled on, as the preparatory trials do). Which state
follows ``tree:ELEMENT:settle`` is the tree's choice, made at run time by the runtime's
tree router (``runtime.tree``) from the label of the element's sensed outcome; the
transition written here goes to the first failure state, so a run without a router never
leaves a tree by chance. Transitions to ``tree`` go to the root's element.

Every declared element gets its states, not only the tree's: a re-planned subtree may
run any of them.
"""

from __future__ import annotations

from dsl import model as m
from dsl.control_modes import Constraint, HoldMode
from dsl.elements import expand_state
from dsl.expression_parser import parse_expression
from dsl.trees import TREE_STATE

SETTLE_S = 0.5
"""How long the peg is held still after each element of a tree [s]: the rest the
preparatory trials hold before they read the next state (``snapfit.prepare.recipes``
takes it from here), so the tree's next element starts from the settled state the
observation model's transitions were measured at."""
NODE_TIMEOUT_S = 5.0
"""An element of a tree that has not ended after this long fails the run [s]."""


def element_state(element: str) -> str:
    """The state that runs ``element`` in a tree."""
    return f"{TREE_STATE}:{element}"


def settle_state(element: str) -> str:
    """The state that holds still after ``element``, before the tree's next choice."""
    return f"{TREE_STATE}:{element}:settle"


def element_of(state: str) -> tuple[str, bool] | None:
    """(element, is_settle) of a lowered state's name, or None for any other state."""
    parts = state.split(":")
    if len(parts) < 2 or parts[0] != TREE_STATE:
        return None
    if len(parts) == 3 and parts[2] == "settle":
        return parts[1], True
    return (parts[1], False) if len(parts) == 2 else None


def final_of(task: m.Task, kind: str) -> str:
    """The task's first final state of ``kind`` (``success`` or ``failure``)."""
    for name, k in task.final.items():
        if k == kind:
            return name
    raise ValueError(f"the task has no final state of kind {kind}")


def lower_tree(task: m.Task) -> m.Task:
    """``task`` with its tree written out as states (unchanged without a tree)."""
    if task.tree is None:
        return task
    fail = final_of(task, "failure")
    root = element_state(task.tree.root.element or "")
    states: dict[str, m.State] = {}
    for name, st in task.states.items():
        fix: dict[str, object] = {"transitions": tuple(t.model_copy(update={"target": root})
                                    if t.target == TREE_STATE else t for t in st.transitions)}
        if st.timeout is not None and st.timeout.target == TREE_STATE:
            fix["timeout"] = st.timeout.model_copy(update={"target": root})
        states[name] = st.model_copy(update=fix)
    hold_all: dict[str, Constraint] = {o: HoldMode() for o in task.outputs}
    settle = parse_expression(f"time_in_state > {SETTLE_S:g} s")
    for el in task.elements:
        run = m.ElementRun(element=el, target=settle_state(el))
        st = m.State(description=f"the tree runs {el}", run=run,
                     timeout=m.Timeout(after_s=NODE_TIMEOUT_S, target=fail))
        states[element_state(el)] = expand_state(task, st)
        states[settle_state(el)] = m.State(
            description=f"held still after {el}; the tree chooses what follows",
            constraints=hold_all, transitions=(m.Transition(condition=settle, target=fail),))
    return task.model_copy(update={"states": states})


__all__ = ["NODE_TIMEOUT_S", "SETTLE_S", "element_of", "element_state", "final_of",
           "lower_tree", "settle_state"]
