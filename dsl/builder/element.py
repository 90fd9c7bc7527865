"""The builder of one task element (``dsl.elements``): ``TaskBuilder.element()`` makes it.

Its constraints are given as a state's (``position``, ``hold``, ``move``, ``force``,
``compliant``), and ``free(out...)`` the outputs it leaves without one on purpose;
``step(out, distance)`` gives its step size and ``stop(condition)`` each
stop threshold. A state runs it with ``StateBuilder.run(element, target)``::

    down = t.element("Downward", "5 mm down, compliant")
    down.compliant(y, 0.01 * N / m, gain=0.5 * mm / s / N)
    down.force(z, 12 * N, gain=1 * mm / s / N)
    down.hold(x, phi, theta)
    down.free(psi)
    down.step(z, -5 * mm)
    down.stop(Fz > 10 * N)
    t.state("downward").run(down, rest)
"""

from __future__ import annotations

from dsl.builder.caller import caller_pos
from dsl.builder.quantities import Quantity
from dsl.builder.record import Record
from dsl.builder.signal_objects import as_condition
from dsl.builder.state import Output, StateBuilder, _at_line, _checked, output_name
from dsl.elements import Element, ElementStep
from dsl.errors import SourcePos
from dsl.expression_tree import Expr


class ElementBuilder(StateBuilder):
    """A task element: a state's constraints, a step, stop thresholds (no exits of its own)."""

    def __init__(self, name: str, description: str, record: Record,
                 pos: SourcePos | None) -> None:
        super().__init__(name, description, record, pos, section="elements")
        self._step: ElementStep | None = None
        self._stops: list[Expr] = []

    def __repr__(self) -> str:
        return f"ElementBuilder({self.name!r})"

    def step(self, out: Output, distance: Quantity) -> None:
        """The step size: the element ends when ``out`` has travelled ``distance`` (signed;
        a length on a length output, an angle on an angle output)."""
        pos = caller_pos()
        path = f"{self._base}.step"
        if self._step is not None:
            self._record.problem(f"element '{self.name}' already has a step"
                                 f"{_at_line(self._step.pos)}; give it only one", pos, path)
            return
        q = _checked(distance, ElementStep, "distance_si")
        self._step = ElementStep(output=output_name(out), distance_si=q.value_si, pos=pos)
        self._record.at(path, pos)
        self._record.quantity(path, q, pos)

    def stop(self, condition: object) -> None:
        """A stop threshold: the element ends when ``condition`` holds (``Fz > 10 * N``)."""
        pos = caller_pos()
        cond = as_condition(condition, "stop()")
        self._record.at(f"{self._base}.stop[{len(self._stops)}]", pos)
        self._stops.append(cond.node)

    def element(self, output_order: list[str]) -> Element:
        """The frozen element."""
        if self._step is None:
            self._record.problem(f"element '{self.name}' has no step: call step(out, "
                                 "distance)", self.pos, f"{self._base}.step")
            step = ElementStep(output="", distance_si=0.0)
        else:
            step = self._step
        return Element(description=self.description,
                       constraints=self.constraints_in(output_order), free=tuple(self._free),
                       step=step, stops=tuple(self._stops), pos=self.pos)


__all__ = ["ElementBuilder"]
