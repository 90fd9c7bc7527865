"""Exits that can never be taken: warnings of ``check``.

Every tick a state checks its ``until`` transitions in the order written, then its timeout
(docs/language.md, "The order exits are checked"). So an exit is dead when

- its condition needs ``time_in_state`` past a bound beyond the state's timeout
  (``until time_in_state > 5 s -> y_contact`` with ``timeout 4 s -> failed``): the timeout
  leaves first, every time; a conjunction with such a term is dead the same way;
- an earlier exit of the same state has the very same condition: the first one that holds
  wins, so the second never does.

A bound equal to the timeout is not reported: which of the two fires then depends on where
the ticks fall.

A state or final state no exit leads to (``dsl.checks`` walks the exits from the start) is
warned of the same way: what it means for the run, and what would make it count.
"""

from __future__ import annotations

from dsl import model as m
from dsl.errors import Diagnostic
from dsl.expression_tree import BoolOp, Compare, Expr, Name, Num
from dsl.trees import TREE_STATE
from dsl.units import TIME, format_quantity

# a < b is b > a: the comparison turned so that time_in_state is on the left.
_TURNED = {"<": ">", "<=": ">=", ">": "<", ">=": "<="}


def _time_bound(cond: Expr) -> float | None:
    """The bound T [s] of ``time_in_state > T`` (or ``>=``, either way round, or one term
    of an ``and``) in ``cond``, the largest one if several; else None."""
    if isinstance(cond, BoolOp) and cond.op == "and":
        bounds = [b for b in map(_time_bound, cond.operands) if b is not None]
        return max(bounds) if bounds else None
    if not isinstance(cond, Compare):
        return None
    op: str = cond.op
    left, right = cond.left, cond.right
    if isinstance(right, Name) and op in _TURNED:
        op, left, right = _TURNED[op], right, left
    if (isinstance(left, Name) and left.id == "time_in_state" and op in (">", ">=")
            and isinstance(right, Num) and right.dims == TIME):
        return right.value_si
    return None


def dead_exit_diagnostics(task: m.Task) -> list[Diagnostic]:
    """A warning at each ``until`` exit that the timeout or an earlier exit always beats."""
    out: list[Diagnostic] = []
    for name, state in task.states.items():
        first_at: dict[str, m.Transition] = {}
        for i, tr in enumerate(state.transitions):
            path, text = f"states.{name}.until[{i}]", tr.condition.to_text()
            at = tr.condition.pos or tr.pos  # the caret on the condition, not the target
            bound = _time_bound(tr.condition)
            if state.timeout is not None and bound is not None and bound > state.timeout.after_s:
                out.append(Diagnostic(
                    f"'{text}' can never hold before the timeout "
                    f"({format_quantity(state.timeout.after_s, TIME)}) leaves state '{name}' "
                    f"for '{state.timeout.target}': the exit to '{tr.target}' is never taken",
                    at, key_path=path, severity="warning",
                    hint=f"lengthen the timeout past {format_quantity(bound, TIME)}, or "
                         "shorten the bound"))
            earlier = first_at.setdefault(text, tr)
            if earlier is not tr:
                line = f"line {earlier.pos.line}, " if earlier.pos is not None else ""
                out.append(Diagnostic(
                    f"'{text}' is already an exit of state '{name}' ({line}to "
                    f"'{earlier.target}'): the first exit that holds wins, so this one, to "
                    f"'{tr.target}', is never taken", at, key_path=path, severity="warning",
                    hint="remove the second exit, or give it another condition"))
    return out


def unreachable_diagnostics(task: m.Task, reached: set[str]) -> list[Diagnostic]:
    """A warning at each state and final state not in ``reached`` (those a path of
    transitions, timeouts and failures leads to from the start), saying what it costs:
    a state that never runs, a final state the run never ends in, a task that can never
    succeed when no success state is reached."""
    out: list[Diagnostic] = []
    start = task.initial
    succeeds = any(v == "success" for k, v in task.final.items() if k in reached)
    for name in task.states:
        if name not in reached:
            out.append(Diagnostic(
                f"state '{name}' is unreachable from '{start}': no exit of a state the run "
                "can reach leads to it, so it never runs", key_path=f"states.{name}",
                severity="warning",
                hint=f"give a reachable state an exit to '{name}', or remove the state"))
    if task.tree is not None and TREE_STATE not in reached:
        out.append(Diagnostic(
            f"the tree is unreachable from '{start}': no exit of a state the run can reach "
            f"goes to '{TREE_STATE}', so its elements never run", key_path="tree",
            severity="warning",
            hint=f"give a reachable state an exit to '{TREE_STATE}' (-> {TREE_STATE}), or "
                 f"remove the tree section"))
    for name, kind in task.final.items():
        if name not in reached:
            then = ("so the task can never succeed" if kind == "success" and not succeeds
                    else f"so no run ends in it ({kind})")
            out.append(Diagnostic(
                f"final state '{name}' is unreachable from '{start}': no exit of a state the "
                f"run can reach leads to it, {then}", key_path=f"final.{name}",
                severity="warning",
                hint=f"give a reachable state an exit to '{name}' (a transition, a timeout "
                     "or on_failure), or remove it"))
    return out
