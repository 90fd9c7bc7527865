"""``assembly-run explain`` for task elements and trees (``dsl.elements``, ``dsl.trees``).

Each element as its constraint table, its step (the condition it ends on) and its stop
thresholds, with the states that run it; the tree as its indented text (the ``.task``
form), its depth and the initial belief.
"""

from __future__ import annotations

from collections.abc import Callable

from dsl import model as m
from dsl.control_modes import Constraint
from dsl.elements import step_condition
from dsl.free_outputs import covered
from dsl.signal_typing import output_dims
from dsl.text.trees import tree_lines
from dsl.text.writer import INDENT, text


def free_lines(task: m.Task, controlled: set[str], said: set[str], warned: bool = True
               ) -> list[str]:
    """``  free: psi`` for the outputs a state or an element leaves free on purpose, and
    (``warned``: where ``check`` warns of them) ``  free, not said to be: x`` for the
    others without a constraint."""
    free = [o for o in task.outputs if o not in controlled]
    meant = [o for o in free if o in said]
    lines = [f"  free: {', '.join(meant)}"] if meant else []
    if warned and len(meant) < len(free):
        lines.append(f"  free, not said to be: {', '.join(o for o in free if o not in meant)}")
    return lines


def element_lines(task: m.Task, table: Callable[[list[list[str]]], list[str]],
                  row: Callable[[m.Task, str, Constraint], list[str]]) -> list[str]:
    """The ``elements`` part of explain; ``table`` and ``row`` are explain's own."""
    lines: list[str] = []
    dims = output_dims(task)
    in_tree = ({n.element for _, n in task.tree.root.walk() if n.element}
               if task.tree is not None else set())
    for name, el in task.elements.items():
        users = [s for s, st in task.states.items() if st.run and st.run.element == name]
        if name in in_tree:
            users.append("the tree")
        lines.append(f"element {name}" + (f": {el.description}" if el.description else ""))
        rows = [["output", "mode", "setpoint", "gain"]]
        rows += [row(task, o, c) for o, c in el.constraints.items()]
        lines += table(rows)
        lines += free_lines(task, covered(el), set(el.free))
        angle = dims.get(el.step.output) == (0, 0, 0, 1)
        lines.append(f"  step: ends when {step_condition(el.step, angle).to_text()}")
        for cond in el.stops:
            lines.append(f"  stop: ends when {cond.to_text()}")
        lines.append(f"  run by: {', '.join(users) or 'no state'}")
        lines.append("")
    if task.tree is not None:
        tree = task.tree
        got: list[str] = []

        def add(line: str, depth: int = 0, *_: object) -> None:
            got.append(INDENT * depth + line)

        tree_lines(tree, add, text)
        lines.append(f"tree (depth {tree.root.depth()} elements, entered by '-> tree')")
        lines += ["  " + g.removeprefix(INDENT) for g in got[1:]]
        lines.append("")
    return lines


def state_run_note(state: m.State) -> str:
    """`` (runs Downward -> rest)`` for a state that runs an element, else ''."""
    return f" (runs {state.run.element} -> {state.run.target})" if state.run else ""


__all__ = ["element_lines", "free_lines", "state_run_note"]
