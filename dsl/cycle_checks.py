"""Counters and cycles of the state machine: ``entries(state)`` names a state, and a cycle
of states that nothing bounds is a warning.

A retry loop (``push -> back_off -> push``) is a cycle of the transition graph. It is
bounded when a condition of one of its states reads ``entries()`` of one of its states
(``until time_in_state > 1.5 s and entries(push) >= 3 -> failed``) or the run's ``time``;
otherwise the machine may go round it until the episode limit, and ``check`` says so.
Cycles are the strongly connected components of the graph (Tarjan's algorithm, iterative,
so a long chain of states does not exhaust the stack).
"""

from __future__ import annotations

from collections.abc import Iterator

from dsl import model as m
from dsl.errors import Diagnostic, SourcePos
from dsl.expression_tree import Call, Expr, Name, walk
from dsl.name_suggestions import unknown


def _conditions(state: m.State) -> Iterator[tuple[Expr, str]]:
    for i, tr in enumerate(state.transitions):
        yield tr.condition, f"until[{i}]"
    for i, cond in enumerate(state.fail_if):
        yield cond, f"fail_if[{i}]"
    for out, c in state.constraints.items():
        expr = getattr(c, "expr", None)
        if expr is not None:
            yield expr, f"constraints.{out}"


def _successors(state: m.State) -> list[str]:
    nxt = [t.target for t in state.transitions]
    nxt += [state.timeout.target] if state.timeout is not None else []
    nxt += [state.on_failure] if state.on_failure is not None else []
    return nxt


def _components(task: m.Task) -> list[list[str]]:
    """The strongly connected components of the states (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    found: list[list[str]] = []
    for root in task.states:
        if root in index:
            continue
        work = [(root, iter(_successors(task.states[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            node, it = work[-1]
            nxt = next((n for n in it if n in task.states), None)
            if nxt is not None:
                if nxt not in index:
                    index[nxt] = low[nxt] = len(index)
                    stack.append(nxt)
                    on_stack.add(nxt)
                    work.append((nxt, iter(_successors(task.states[nxt]))))
                elif nxt in on_stack:
                    low[node] = min(low[node], index[nxt])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                comp = []
                while True:
                    top = stack.pop()
                    on_stack.discard(top)
                    comp.append(top)
                    if top == node:
                        break
                found.append(comp[::-1])
    return found


def cycle_diagnostics(task: m.Task) -> list[Diagnostic]:
    """``entries()`` of an unknown state (an error); unbounded cycles (warnings)."""
    found: list[Diagnostic] = []
    names = [*task.states, *task.final]
    reads: dict[str, set[str]] = {}  # state -> the states whose entries it reads (+ "time")
    for sname, state in task.states.items():
        seen = reads.setdefault(sname, set())
        for cond, where in _conditions(state):
            for node in walk(cond):
                if isinstance(node, Name) and node.id == "time":
                    seen.add("time")
                if isinstance(node, Call) and node.fn == "entries" and node.args and \
                        isinstance(node.args[0], Name):
                    target = node.args[0].id
                    seen.add(target)
                    if target not in names:
                        found.append(Diagnostic(unknown("state", target, names, "states"),
                                                node.args[0].pos,
                                                key_path=f"states.{sname}.{where}"))
    for comp in _components(task):
        single = len(comp) == 1
        if single and comp[0] not in _successors(task.states[comp[0]]):
            continue  # no cycle
        members = set(comp)
        if any(reads[s] & (members | {"time"}) for s in comp):
            continue
        first = comp[0]
        path = _ring(task, first, members)
        last = path[-1]
        pos, where = _closing_exit(task.states[last], first)
        ring = " -> ".join([*path, first])
        found.append(Diagnostic(
            f"the states {ring} form a cycle that nothing bounds: the machine may go round "
            "it until the episode limit", pos, key_path=f"states.{last}{where}",
            severity="warning",
            hint=f"count the tries, e.g. 'until ... and entries({first}) >= 3 -> failed' "
                 f"in state '{first}'"))
    return found


def _ring(task: m.Task, first: str, members: set[str]) -> list[str]:
    """The states of a shortest way round from ``first`` back to it inside its component
    ``members`` (a component's own order need not be a path), ``first`` leading."""
    came: dict[str, str] = {}
    frontier = [first]
    while frontier:
        later: list[str] = []
        for state in frontier:
            for nxt in _successors(task.states[state]):
                if nxt == first:
                    path = [state]
                    while path[-1] != first:
                        path.append(came[path[-1]])
                    return path[::-1]
                if nxt in members and nxt not in came:
                    came[nxt] = state
                    later.append(nxt)
        frontier = later
    raise AssertionError(f"no way round from {first!r} in its own component")


def _closing_exit(state: m.State, target: str) -> tuple[SourcePos | None, str]:
    """Where ``state``'s first exit to ``target`` is written and its key path suffix
    (the state itself for an ``on_failure``, which has no node of its own)."""
    for i, tr in enumerate(state.transitions):
        if tr.target == target:
            return tr.pos or state.pos, f".until[{i}]"
    if state.timeout is not None and state.timeout.target == target:
        return state.timeout.pos or state.pos, ".timeout"
    return state.pos, ".on_failure"
