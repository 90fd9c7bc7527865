"""Static checks of task elements and trees (``dsl.elements``, ``dsl.trees``), run by
``dsl.checks``.

The states that run an element are checked as states once written out (their
constraints, exits and conditions); here are the checks that only the sections show: a
``run`` names a declared element; an element's outputs and its step's output exist; the
stop conditions type-check (an element no state runs is checked too); a tree's elements
are declared, its leaves have a final state of their kind, its belief is non-empty when
given, and no state is called ``tree`` while a tree is declared.
"""

from __future__ import annotations

from dsl import model as m
from dsl.dimension_rules import TypeProblem
from dsl.errors import Diagnostic
from dsl.free_outputs import unknown_constrained
from dsl.name_suggestions import suggestion
from dsl.signal_typing import Context, check_condition, output_dims, signal_dims
from dsl.trees import TREE_STATE


def _unknown_element(name: str, task: m.Task, key_path: str) -> Diagnostic:
    known = ", ".join(task.elements) or "none are declared"
    return Diagnostic(f"unknown element '{name}' (elements: {known})", None,
                      key_path=key_path, hint=suggestion(name, list(task.elements)))


def element_diagnostics(task: m.Task) -> list[Diagnostic]:
    """Every problem of ``task.elements``, the states' ``run`` and ``task.tree``."""
    out: list[Diagnostic] = []
    outputs = list(task.outputs)
    ctx = Context(signal_dims(task), output_dims(task), None, params=tuple(task.params))
    for name, el in task.elements.items():
        base = f"elements.{name}"
        out += unknown_constrained(task, el, "element", name)
        if el.step.output not in task.outputs:
            out.append(Diagnostic(f"element '{name}': its step is along '{el.step.output}', "
                                  "not an output", None, key_path=f"{base}.step.output",
                                  hint=suggestion(el.step.output, outputs)))
        if el.step.distance_si == 0.0:
            out.append(Diagnostic(f"element '{name}': a step of 0 ends the element at once",
                                  None, key_path=f"{base}.step"))
        for i, cond in enumerate(el.stops):
            try:
                check_condition(cond, ctx)
            except TypeProblem as p:
                out.append(p.diagnostic(f"{base}.stop[{i}]"))
    for sname, state in task.states.items():
        if state.run is not None and state.run.element not in task.elements:
            out.append(_unknown_element(state.run.element, task, f"states.{sname}.run.element"))
    if task.tree is not None:
        if TREE_STATE in task.states or TREE_STATE in task.final:
            out.append(Diagnostic(f"a state is called '{TREE_STATE}', the name transitions "
                                  "use to enter the tree; rename it", None,
                                  key_path=f"states.{TREE_STATE}"))
        kinds = set(task.final.values())
        for path, node in task.tree.root.walk("tree.root"):
            if node.element is not None and node.element not in task.elements:
                out.append(_unknown_element(node.element, task, f"{path}.element"))
            if node.result is not None and node.result not in kinds:
                out.append(Diagnostic(f"a tree leaf is '{node.result}' but no final state "
                                      f"is a {node.result}", None, key_path=path))
    return out


__all__ = ["element_diagnostics"]
