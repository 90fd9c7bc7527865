"""Task elements: named, reusable groups of constraints with a step and stop thresholds.

A task element (the task sequence tree method, docs/elements.md) is declared once in the
``elements`` section and used by name: a state runs it (``run Downward -> rest``) and a
tree's decision node runs it. An element holds

- ``constraints``: one per output, as a state writes them (position, force, compliant,
  hold, with gains, stiffness and targets), and ``free``: the outputs it leaves without
  one on purpose;
- ``step``: its step size, a signed travel along one output (``step z -5 mm``): the
  element ends when ``travel(z)`` has passed it;
- ``stops``: its stop thresholds, conditions on the sensed wrench (``Fz > 10 N``,
  ``abs(Mtheta) > 1 N m``): the element ends when one holds.

Parameterised: every quantity of an element may be a task parameter or an expression of
parameters (``step y -slide_step``), so one ``param`` retunes every element that uses it
(and ``--param`` retunes a run); a state that runs an element may also give its own
constraint on one of the element's outputs, which replaces the element's there.

Expansion. :func:`expand` writes each running state out in full: the element's constraints
(under the state's own) and its exits (the step first, then the stops, in order, all to the
``run`` target) before the state's own transitions. The loaders and the builder apply it
once, so the solver and the runtime see plain states; the state keeps ``run`` so the
writers write ``run NAME -> TARGET`` back and the runtime can report what ended the
element (:func:`element_end`).
"""

from __future__ import annotations

import math
from typing import Annotated, Any, ClassVar

from pydantic import field_serializer

from dsl import model as m
from dsl import units as u
from dsl.chains import coord_is_angle
from dsl.control_modes import Constraint
from dsl.expression_tree import Call, Compare, Expr, Name, Num
from dsl.fields import Q
from dsl.node import Node


class ElementStep(Node):
    """The step size: ``distance_si`` along ``output`` (m on a length, rad on an angle),
    signed; the element ends when the output's travel since its start has passed it."""

    output: str
    distance_si: Annotated[float, Q(None, "step", "a step size")]


class Element(Node):
    """A task element: constraints per output, a step, stop thresholds (module docstring).

    ``free`` names the outputs the element leaves without a constraint on purpose, as a
    state's does (``dsl.free_outputs``: ``check`` warns of an output left out otherwise)."""

    description: str = ""
    constraints: dict[str, Constraint]
    free: tuple[str, ...] = ()
    step: ElementStep
    stops: tuple[Expr, ...] = ()
    # Omitted from JSON when empty, so an element without one keeps its golden form.
    _omit_if_empty: ClassVar[tuple[str, ...]] = ("param_exprs", "free")

    @field_serializer("stops")
    def _stop_text(self, conds: tuple[Expr, ...]) -> list[str]:
        return [c.to_text() for c in conds]

    def n_exits(self) -> int:
        """How many transitions the element adds to a state: the step, then each stop."""
        return 1 + len(self.stops)


def step_condition(step: ElementStep, is_angle: bool) -> Expr:
    """``travel(out) < -5 mm`` (or ``>`` for a positive step), in mm or deg as written."""
    dims = u.ANGLE if is_angle else u.LENGTH
    unit, scale = ("deg", math.pi / 180.0) if is_angle else ("mm", 1e-3)
    source = step.src("distance_si")
    num = Num(value_si=step.distance_si, unit_text=unit, dims=dims,
              written=round(step.distance_si / scale, 9), source=source)
    travel = Call(fn="travel", args=(Name(id=step.output),))
    return Compare(op="<" if step.distance_si < 0 else ">", left=travel, right=num)


def element_exits(element: Element, target: str, is_angle: bool,
                  pos: Any = None) -> tuple[m.Transition, ...]:
    """The transitions a running state gets from ``element``: step first, then stops."""
    conds = (step_condition(element.step, is_angle), *element.stops)
    return tuple(m.Transition(condition=c, target=target, pos=pos) for c in conds)


def _is_angle(task: m.Task, output: str) -> bool:
    out = task.outputs.get(output)
    if out is None or not isinstance(out.expr, Name):
        return False
    return any(coord_is_angle(ch, out.expr.id) for ch in task.chains.values())


def expand_state(task: m.Task, state: m.State) -> m.State:
    """``state`` with its element written out (unchanged without ``run``, or when the
    element is unknown: ``dsl.element_checks`` reports that)."""
    run = state.run
    if run is None or run.element not in task.elements:
        return state
    el = task.elements[run.element]
    merged = {**el.constraints, **state.constraints}
    order = list(task.outputs)
    constraints = {k: merged[k] for k in sorted(
        merged, key=lambda k: order.index(k) if k in order else len(order))}
    exits = element_exits(el, run.target, _is_angle(task, el.step.output), run.pos)
    return state.model_copy(update={"constraints": constraints,
                                    "transitions": exits + state.transitions})


def own_parts(task: m.Task, state: m.State) -> tuple[dict[str, Constraint],
                                                     tuple[m.Transition, ...]]:
    """The constraints and transitions ``state`` gives itself (what the writers write):
    without what its element added."""
    run = state.run
    if run is None or run.element not in task.elements:
        return dict(state.constraints), state.transitions
    el = task.elements[run.element]
    own = {k: c for k, c in state.constraints.items() if el.constraints.get(k) != c}
    return own, state.transitions[el.n_exits():]


def expand(task: m.Task) -> m.Task:
    """The task with every element-running state written out (see the module docstring)."""
    if not task.elements or not any(s.run for s in task.states.values()):
        return task
    states = {name: expand_state(task, s) for name, s in task.states.items()}
    return task.model_copy(update={"states": states})


def element_end(task: m.Task, state: str, transition_index: int | None) -> str | None:
    """What ended a visit of ``state``, when it runs an element: ``"step"`` (its step
    passed), ``"threshold"`` (a stop threshold passed), ``"other"`` (a transition, a guard
    or a timeout of the state itself); None for a state that runs no element.

    ``transition_index`` is the index of the transition taken, None when no transition
    was (a timeout, a guard)."""
    st = task.states.get(state)
    if st is None or st.run is None or st.run.element not in task.elements:
        return None
    if transition_index is None:
        return "other"
    if transition_index == 0:
        return "step"
    if transition_index < task.elements[st.run.element].n_exits():
        return "threshold"
    return "other"


__all__ = ["Element", "ElementStep", "element_end", "element_exits", "expand",
           "expand_state", "own_parts", "step_condition"]
