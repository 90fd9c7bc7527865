"""Outputs a state leaves without a constraint: on purpose (``free``) or by mistake.

An output without a constraint has weight 0 in the joint-rate solution: nothing holds it,
so it goes wherever the other outputs' motions take it (docs/language.md, "States"). That
is sometimes meant (a rotation about the tool axis the task does not care about) and
often a slip (``hold x y phi theta`` with ``psi`` forgotten). ``free OUT...`` (``free:
[OUT]`` in YAML) says it is meant; ``check`` warns of an output left out without it, and
refuses a ``free`` name that is no output, or an output that is free and constrained.
"""

from __future__ import annotations

from dsl import model as m
from dsl.control_modes import SpiralMode
from dsl.errors import Diagnostic
from dsl.limits import MAX_UNKNOWN_IN_LIST
from dsl.name_suggestions import listing, unknown


def covered(state: m.State) -> set[str]:
    """The outputs ``state``'s constraints control (a spiral's partner among them)."""
    out = set(state.constraints)
    out |= {c.partner for c in state.constraints.values() if isinstance(c, SpiralMode)}
    return out


def _free_names(task: m.Task, sname: str, state: m.State,
                controlled: set[str]) -> list[Diagnostic]:
    """Errors of ``state``'s ``free`` list: a name that is no output, twice, constrained.

    Past MAX_UNKNOWN_IN_LIST unknown names, one more error counts the rest: a list of
    5,000 names that are no output is a mistake of another kind than a misspelt one."""
    found: list[Diagnostic] = []
    outputs = list(task.outputs)
    seen: set[str] = set()
    unknown_names: list[tuple[int, str]] = []
    for i, out in enumerate(state.free):
        at = f"states.{sname}.free[{i}]"  # the name itself, in both syntaxes
        if out not in task.outputs:
            unknown_names.append((i, out))
            if len(unknown_names) <= MAX_UNKNOWN_IN_LIST:
                found.append(Diagnostic(unknown("output", out, outputs, "outputs"), None,
                                        key_path=at))
        elif out in seen:
            found.append(Diagnostic(f"'{out}' is named free twice in state '{sname}'", None,
                                    key_path=at))
        elif out in controlled:
            found.append(Diagnostic(
                f"'{out}' is both free and constrained in state '{sname}'; 'free' names the "
                "outputs the state gives no constraint", None, key_path=at))
        seen.add(out)
    rest = unknown_names[MAX_UNKNOWN_IN_LIST:]
    if rest:
        found.append(Diagnostic(
            f"{len(rest):,} more names in the free list of state '{sname}' are no output: "
            f"{listing([repr(n) for _, n in rest])}; outputs are {listing(outputs)}", None,
            key_path=f"states.{sname}.free[{rest[0][0]}]",
            hint="'free' names the outputs the state gives no constraint on purpose"))
    return found


def _left_out(what: str, left: list[str], key_path: str, where: str = "") -> Diagnostic:
    names, one = " ".join(left), len(left) == 1
    it = "it" if one else "them"
    return Diagnostic(
        f"{what} {', '.join(repr(o) for o in left)} no constraint: nothing holds {it}, so "
        f"{'it drifts' if one else 'they drift'} wherever the other outputs' motions take the "
        "tool", None, key_path=key_path, severity="warning",
        hint=f"write 'hold {names}' to keep {it} still, or 'free {names}' if that is meant "
             f"(YAML: free: [{', '.join(left)}]){where}")


def free_output_diagnostics(task: m.Task) -> list[Diagnostic]:
    """A ``free`` name that is no output, given twice or also constrained (errors); the
    outputs a state leaves out without naming them free (a warning per state, or one at
    the output for an output every such state leaves out)."""
    found: list[Diagnostic] = []
    left: dict[str, list[str]] = {}
    held: set[str] = set()  # outputs some state controls, one running an element included
    for sname, state in task.states.items():
        controlled = covered(state)
        held |= controlled
        found += _free_names(task, sname, state, controlled)
        if state.run is None:  # a state running an element: checked with the element
            left[sname] = [o for o in task.outputs
                           if o not in controlled and o not in state.free]
    everywhere = [o for o in task.outputs
                  if o not in held and left and all(o in v for v in left.values())]
    if len(left) > 1:
        for out in everywhere:
            found.append(_left_out("every state gives", [out], f"outputs.{out}",
                                   " in each state, or remove the output"))
    else:
        everywhere = []
    for sname, outs in left.items():
        outs = [o for o in outs if o not in everywhere]
        if outs:
            found.append(_left_out(f"state '{sname}' gives", outs, f"states.{sname}"))
    return found


__all__ = ["covered", "free_output_diagnostics"]
