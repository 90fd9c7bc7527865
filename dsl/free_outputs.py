"""Outputs a state or a task element leaves without a constraint: on purpose (``free``) or
by mistake.

An output without a constraint has weight 0 in the joint-rate solution: nothing holds it,
so it goes wherever the other outputs' motions take it (docs/language.md, "States"). That
is sometimes meant (a rotation about the tool axis the task does not care about) and
often a slip (``hold x y phi theta`` with ``psi`` forgotten). ``free OUT...`` (``free:
[OUT]`` in YAML) says it is meant, in a state or in an element (docs/elements.md);
``check`` warns of an output left out without it, and refuses a ``free`` name that is no
output, or an output that is free and constrained.

A state that runs an element is checked with the element: its outputs are the element's
(a tree runs an element with no state's constraints added, so the element itself must
account for every output), and the state's own constraints only replace some of them.
"""

from __future__ import annotations

from dataclasses import dataclass

from dsl import model as m
from dsl.control_modes import SpiralMode
from dsl.elements import Element, own_parts
from dsl.errors import Diagnostic
from dsl.name_suggestions import unknown_in_list


def covered(block: m.State | Element) -> set[str]:
    """The outputs the constraints of ``block`` (a state or an element) control, a spiral's
    partner among them."""
    out = set(block.constraints)
    out |= {c.partner for c in block.constraints.values() if isinstance(c, SpiralMode)}
    return out


def unknown_constrained(task: m.Task, block: m.State | Element, kind: str, name: str
                        ) -> list[Diagnostic]:
    """Errors of the outputs the constraints of ``block`` (the ``kind`` ``"state"`` or
    ``"element"`` called ``name``) name that are no output of ``task``, at their key paths
    (``states.s.constraints.a0``), capped as every list of names: one ``hold`` line may
    list thousands. A state's constraints are its own: those its element adds are the
    element's errors (each was reported twice, the second time at the state's first line)."""
    own = own_parts(task, block)[0] if isinstance(block, m.State) else block.constraints
    base = f"{kind}s.{name}.constraints"
    names = [(out, f"{base}.{out}") for out in own if out not in task.outputs]
    return unknown_in_list(names, list(task.outputs), "output", "outputs",
                           f"the constraints of {kind} '{name}'",
                           "constraints are on the outputs the task declares")


@dataclass(frozen=True)
class _Block:
    """A state or an element, as this check sees it: what it is (``"state"``, ``"element"``),
    its name and key path, the outputs it controls and the ones it names free."""

    kind: str
    name: str
    base: str
    controlled: set[str]
    free: tuple[str, ...]

    @property
    def title(self) -> str:
        return f"{self.kind} '{self.name}'"


def _free_names(task: m.Task, block: _Block) -> list[Diagnostic]:
    """Errors of ``block``'s ``free`` list: a name that is no output (capped as
    :func:`dsl.name_suggestions.unknown_in_list` caps every list of names), twice,
    constrained."""
    found: list[Diagnostic] = []
    seen: set[str] = set()
    unknown_names: list[tuple[str, str]] = []
    for i, out in enumerate(block.free):
        at = f"{block.base}.free[{i}]"  # the name itself, in both syntaxes
        if out not in task.outputs:
            unknown_names.append((out, at))
        elif out in seen:
            found.append(Diagnostic(f"'{out}' is named free twice in {block.title}", None,
                                    key_path=at))
        elif out in block.controlled:
            found.append(Diagnostic(
                f"'{out}' is both free and constrained in {block.title}; 'free' names the "
                f"outputs the {block.kind} gives no constraint", None, key_path=at))
        seen.add(out)
    return found + unknown_in_list(
        unknown_names, list(task.outputs), "output", "outputs",
        f"the free list of {block.title}",
        f"'free' names the outputs the {block.kind} gives no constraint on purpose")


def _left_out(what: str, left: list[str], key_path: str, where: str = "") -> Diagnostic:
    names, one = " ".join(left), len(left) == 1
    it = "it" if one else "them"
    return Diagnostic(
        f"{what} {', '.join(repr(o) for o in left)} no constraint: nothing holds {it}, so "
        f"{'it drifts' if one else 'they drift'} wherever the other outputs' motions take the "
        "tool", None, key_path=key_path, severity="warning",
        hint=f"write 'hold {names}' to keep {it} still, or 'free {names}' if that is meant "
             f"(YAML: free: [{', '.join(left)}]){where}")


def _blocks(task: m.Task) -> list[_Block]:
    """Every state, then every element."""
    out = [_Block("state", n, f"states.{n}", covered(s), s.free)
           for n, s in task.states.items()]
    out += [_Block("element", n, f"elements.{n}", covered(el), el.free)
            for n, el in task.elements.items()]
    return out


def free_output_diagnostics(task: m.Task) -> list[Diagnostic]:
    """A ``free`` name that is no output, given twice or also constrained (errors); the
    outputs a state or an element leaves out without naming them free (a warning per state
    or element, or one at the output for an output every such one leaves out)."""
    found: list[Diagnostic] = []
    left: list[tuple[_Block, list[str]]] = []
    held: set[str] = set()  # outputs some state or element controls
    for block in _blocks(task):
        held |= block.controlled
        found += _free_names(task, block)
        state = task.states.get(block.name) if block.kind == "state" else None
        if state is None or state.run is None:  # a state running an element: see above
            left.append((block, [o for o in task.outputs
                                 if o not in block.controlled and o not in block.free]))
    everywhere = [o for o in task.outputs
                  if o not in held and left and all(o in v for _, v in left)]
    if len(left) > 1:
        who = "every state" + (" and element" if task.elements else "")
        for out in everywhere:
            found.append(_left_out(f"{who} gives", [out], f"outputs.{out}",
                                   f" in each {who.removeprefix('every ')}, or remove the "
                                   "output"))
    else:
        everywhere = []
    for block, outs in left:
        outs = [o for o in outs if o not in everywhere]
        if outs:
            found.append(_left_out(f"{block.title} gives", outs, block.base))
    return found


__all__ = ["covered", "free_output_diagnostics", "unknown_constrained"]
