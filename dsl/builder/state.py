"""One state of the machine, built call by call: a constraint per output, then its exits.

::

    search = t.state("fast_z_search", "Down fast to just above the box.")
    search.hold(x, y, phi, theta, psi)
    search.move(z, -40 * mm_s)
    search.until(z < 9 * mm, "slow_z_search")
    search.timeout(2 * s, failed)

Each call records the caller's line; problems that need the whole task (an unknown target,
a force setpoint on an angle output) are reported by ``TaskBuilder.build()`` at that line.
"""

from __future__ import annotations

from typing import Protocol

from dsl import control_modes as cm
from dsl import model as m
from dsl.builder.caller import caller_pos
from dsl.builder.parts import make
from dsl.builder.quantities import Quantity, as_quantity, si_of
from dsl.builder.record import Record
from dsl.builder.signal_objects import Signal, as_condition
from dsl.errors import SourcePos
from dsl.expression_tree import Name
from dsl.fields import q_of
from dsl.node import Node


class Named(Protocol):
    """Anything a transition may go to: a state or final-state handle."""

    @property
    def name(self) -> str: ...


Target = str | Named
Output = Signal | str


def target_name(target: Target) -> str:
    """The state name of a transition target (a name or a handle)."""
    if isinstance(target, str):
        return target
    name = getattr(target, "name", None)
    if isinstance(name, str):
        return name
    raise TypeError(f"a transition goes to a state: its name or its handle, got {target!r}")


def output_name(out: Output) -> str:
    """The name of an output given as its handle (from ``outputs()``) or its name."""
    if isinstance(out, str):
        return out
    if isinstance(out, Signal) and isinstance(out.node, Name):
        return out.node.id
    raise TypeError(f"a constraint acts on an output: its handle or its name, got {out!r}")


def _at_line(first: SourcePos | None) -> str:
    """`` (at line 12)``: where the first of two calls that may be made once was made."""
    return f" (at line {first.line})" if first is not None else ""


def _checked(value: object, model: type[Node], field: str) -> Quantity:
    """``value`` as a quantity for ``model.field``: finite and in its range (dsl.fields)."""
    q = as_quantity(value, q_of(model, field).what)
    si_of(q, q_of(model, field))
    return q


class FinalState:
    """A final state (``success`` or ``failure``): a target with no constraints or exits."""

    def __init__(self, name: str) -> None:
        self.name = name

    def __repr__(self) -> str:
        return f"FinalState({self.name!r})"


class StateBuilder:
    """The builder of one state; ``TaskBuilder.state()`` makes it, ``build()`` reads it."""

    def __init__(self, name: str, description: str, record: Record,
                 pos: SourcePos | None, section: str = "states") -> None:
        self.name = name
        self.description = description
        self.pos = pos
        self._record = record
        self._base = f"{section}.{name}"
        self._run: m.ElementRun | None = None
        self._constraints: dict[str, tuple[cm.Constraint, SourcePos | None]] = {}
        self._claimed: dict[str, tuple[cm.Constraint, SourcePos | None]] = {}  # by a spiral
        self._free: list[str] = []
        self._stores: list[m.Store] = []
        self._transitions: list[m.Transition] = []
        self._fail_if: list[m.Transition] = []
        self._timeout: m.Timeout | None = None
        self._timeout_pos: SourcePos | None = None
        record.at(self._base, pos)

    def __repr__(self) -> str:
        return f"StateBuilder({self.name!r})"

    # --- constraints ---------------------------------------------------------------------

    def _constrain(self, out: Output, mode: cm.Constraint, pos: SourcePos | None,
                   quantities: dict[str, Quantity]) -> None:
        name = output_name(out)
        path = f"{self._base}.constraints.{name}"
        if name in self._constraints or name in self._claimed:
            first, where = self._constraints.get(name) or self._claimed[name]
            self._record.problem(f"output '{name}' already has a {first.mode} constraint in "
                                 f"state '{self.name}'{_at_line(where)}; give each output "
                                 "one constraint",
                                 pos, path)
            return
        self._constraints[name] = (mode, pos)
        self._record.at(path, pos)
        for field, q in quantities.items():
            key = f"{path}.{mode.mode}" + ("" if field == mode.mode else f".{field}")
            self._record.quantity(key, q, pos)

    def _rate(self, gain: Quantity | None) -> float | None:
        return None if gain is None else si_of(gain, q_of(cm.PositionMode, "gain_per_s"))

    def _effort(self, mode: type[cm.ForceMode | cm.CompliantMode], field: str,
                value: Quantity, gain: Quantity | None
                ) -> tuple[float, float | None, dict[str, Quantity]]:
        """The setpoint or stiffness ``field`` and the optional gain of a force or
        compliant constraint: SI values (range-checked) and the quantities as written, kept
        for the unit check against the output at ``build()``."""
        key = q_of(mode, field).key
        kept = {key: _checked(value, mode, field)}
        if gain is not None:
            kept["gain"] = _checked(gain, mode, "gain_si")
        g = kept.get("gain")
        return kept[key].value_si, None if g is None else g.value_si, kept

    def position(self, out: Output, setpoint: Quantity | Signal, *, relative: bool = False,
                 gain: Quantity | None = None) -> None:
        """Position control of ``out`` to ``setpoint`` (added to the entry value if
        ``relative``); ``gain`` [1/s] overrides the default position gain."""
        pos = caller_pos()
        if isinstance(setpoint, Signal):  # read every tick: ``1 * mm_s * time_in_state``
            mode = cm.PositionMode(setpoint_si=0.0, expr=setpoint.node, relative=relative,
                                   gain_per_s=self._rate(gain), pos=pos)
            self._constrain(out, mode, pos, {})
            return
        q = _checked(setpoint, cm.PositionMode, "setpoint_si")
        mode = cm.PositionMode(setpoint_si=q.value_si, relative=relative,
                               gain_per_s=self._rate(gain), pos=pos)
        self._constrain(out, mode, pos, {"position": q})

    def hold(self, *outs: Output, gain: Quantity | None = None) -> None:
        """Hold each of ``outs`` at the value it had when the state was entered."""
        pos = caller_pos()
        rate = self._rate(gain)
        for out in outs:
            self._constrain(out, cm.HoldMode(gain_per_s=rate, pos=pos), pos, {})

    def free(self, *outs: Output) -> None:
        """Leave each of ``outs`` without a constraint, on purpose (``free`` in a task
        file): it goes wherever the other outputs' motions take the tool. ``build()`` warns
        of an output a state (or an element) leaves out without this."""
        pos = caller_pos()
        for out in outs:
            self._record.at(f"{self._base}.free[{len(self._free)}]", pos)
            self._free.append(output_name(out))

    def move(self, out: Output, velocity: Quantity | Signal, *,
             profile: str | None = None) -> None:
        """Velocity control: move ``out`` at ``velocity`` (the search of a guarded motion).

        ``profile``: a learned approach model file (relative to the task file's folder):
        fast until the output passes the model's edge, then ``velocity`` (docs/approach.md).
        """
        pos = caller_pos()
        where = pos if profile is not None else None
        if isinstance(velocity, Signal):  # read every tick
            self._constrain(out, cm.VelocityMode(velocity_si=0.0, expr=velocity.node, pos=pos,
                                                 profile=profile, profile_pos=where), pos, {})
            return
        q = _checked(velocity, cm.VelocityMode, "velocity_si")
        self._constrain(out, cm.VelocityMode(velocity_si=q.value_si, pos=pos, profile=profile,
                                             profile_pos=where), pos, {"velocity": q})

    def force(self, out: Output, setpoint: Quantity | Signal, *,
              gain: Quantity | None = None) -> None:
        """Force control of ``out`` to ``setpoint`` (a force on a length output, a torque on
        an angle output); ``gain`` overrides the default force or torque gain."""
        pos = caller_pos()
        if isinstance(setpoint, Signal):  # read every tick
            kept = {} if gain is None else {"gain": _checked(gain, cm.ForceMode, "gain_si")}
            mode = cm.ForceMode(setpoint_si=0.0, expr=setpoint.node,
                                gain_si=kept["gain"].value_si if kept else None, pos=pos)
            self._constrain(out, mode, pos, kept)
            return
        value, g, kept = self._effort(cm.ForceMode, "setpoint_si", setpoint, gain)
        self._constrain(out, cm.ForceMode(setpoint_si=value, gain_si=g, pos=pos), pos, kept)

    def spiral(self, out: Output, partner: Output, *, pitch: Quantity, speed: Quantity,
               radius: Quantity, gain: Quantity | None = None) -> None:
        """A spiral search in the plane of ``out`` and ``partner`` (two length outputs)
        around their entry values (docs/language.md, "Search patterns")."""
        pos = caller_pos()
        fields = {f: si_of(v, q_of(cm.SpiralMode, f)) for f, v in
                  (("pitch_m", pitch), ("speed_m_s", speed), ("radius_m", radius))}
        mode = make(cm.SpiralMode, "spiral()", partner=output_name(partner),
                    gain_per_s=self._rate(gain), **fields)
        self._constrain(out, mode, pos, {})
        self._claim(partner, mode, pos)

    def wiggle(self, out: Output, amplitude: Quantity, frequency: Quantity, *,
               gain: Quantity | None = None) -> None:
        """A sine of ``amplitude`` at ``frequency`` around the entry value of ``out``."""
        pos = caller_pos()
        q = _checked(amplitude, cm.WiggleMode, "amplitude_si")
        mode = make(cm.WiggleMode, "wiggle()", amplitude_si=q.value_si,
                    frequency_hz=si_of(frequency, q_of(cm.WiggleMode, "frequency_hz")),
                    gain_per_s=self._rate(gain))
        self._constrain(out, mode, pos, {"wiggle": q})

    def _claim(self, out: Output, mode: cm.Constraint, pos: SourcePos | None) -> None:
        """The spiral's second output: taken, so that another constraint on it is refused."""
        name = output_name(out)
        if name in self._constraints or name in self._claimed:
            self._record.problem(f"output '{name}' already has a constraint in state "
                                 f"'{self.name}'; the spiral takes it", pos,
                                 f"{self._base}.constraints.{name}")
        self._claimed[name] = (mode, pos)

    def compliant(self, out: Output, stiffness: Quantity, *,
                  gain: Quantity | None = None) -> None:
        """A spring of ``stiffness`` around the entry value of ``out``."""
        pos = caller_pos()
        value, g, kept = self._effort(cm.CompliantMode, "stiffness_si", stiffness, gain)
        mode = make(cm.CompliantMode, "compliant()", stiffness_si=value, gain_si=g)
        self._constrain(out, mode, pos, kept)

    def store(self, name: str, value: Signal, *, on_exit: bool = False) -> Signal:
        """Keep ``value`` as ``name`` when the state is entered (``on_exit``: when a
        transition leaves it); returns the stored value as a signal for later states."""
        pos = caller_pos()
        if not isinstance(value, Signal):
            raise TypeError(f"store() keeps a signal such as y or Fz; got {value!r}")
        self._record.at(f"{self._base}.store[{len(self._stores)}]", pos)
        self._stores.append(m.Store(name=name, expr=value.node,
                                    when="exit" if on_exit else "entry", pos=pos))
        return Signal(Name(id=name, pos=pos), value.dims)

    # --- exits ---------------------------------------------------------------------------

    def until(self, condition: object, target: Target) -> None:
        """Leave for ``target`` when ``condition`` holds; checked every tick, in call order."""
        pos = caller_pos()
        cond = as_condition(condition, "until()")
        self._record.at(f"{self._base}.until[{len(self._transitions)}]", pos)
        self._transitions.append(m.Transition(condition=cond.node, target=target_name(target),
                                              pos=pos))

    def fail_if(self, condition: object, target: Target) -> None:
        """A guard: when ``condition`` holds, the state leaves for ``target`` (its failure
        state, one per state)."""
        pos = caller_pos()
        cond = as_condition(condition, "fail_if()")
        name = target_name(target)
        if self._fail_if and self._fail_if[0].target != name:
            self._record.problem(f"state '{self.name}' already fails to "
                                 f"'{self._fail_if[0].target}'; a state has one failure state",
                                 pos, f"{self._base}.on_failure")
        self._record.at(f"{self._base}.fail_if[{len(self._fail_if)}]", pos)
        self._record.at(f"{self._base}.on_failure", pos)
        self._fail_if.append(m.Transition(condition=cond.node, target=name, pos=pos))

    def timeout(self, after: Quantity, target: Target) -> None:
        """Leave for ``target`` when the state has lasted ``after`` (a time)."""
        pos = caller_pos()
        what = f"the timeout of state '{self.name}'"
        timeout = make(m.Timeout, what, after_s=si_of(after, q_of(m.Timeout, "after_s")),
                       target=target_name(target))
        if self._timeout is not None:
            self._record.problem(f"state '{self.name}' already has a timeout"
                                 f"{_at_line(self._timeout_pos)}; give it only one",
                                 pos, f"{self._base}.timeout")
            return
        self._timeout = timeout
        self._timeout_pos = pos
        self._record.at(f"{self._base}.timeout", pos)

    def run(self, element: Named | str, target: Target) -> None:
        """Run the task element ``element`` (``TaskBuilder.element``); leave for ``target``
        when it ends (its step or a stop threshold). Constraints given here replace the
        element's on their outputs."""
        pos = caller_pos()
        name = element if isinstance(element, str) else element.name
        if self._run is not None:
            self._record.problem(f"state '{self.name}' already runs '{self._run.element}'; "
                                 "a state runs one element", pos, f"{self._base}.run")
            return
        self._run = m.ElementRun(element=name, target=target_name(target), pos=pos)
        self._record.at(f"{self._base}.run", pos)

    # --- the model -----------------------------------------------------------------------

    def constraints_in(self, output_order: list[str]) -> dict[str, cm.Constraint]:
        """The constraints given, in the task's output order (then any others)."""
        rank = {name: i for i, name in enumerate(output_order)}
        names = sorted(self._constraints, key=lambda n: rank.get(n, len(rank)))
        return {n: self._constraints[n][0] for n in names}

    def build(self, output_order: list[str]) -> m.State:
        """The frozen state; constraints in the task's output order (then any others)."""
        return m.State(
            description=self.description,
            constraints=self.constraints_in(output_order),
            free=tuple(self._free),
            transitions=tuple(self._transitions),
            timeout=self._timeout,
            fail_if=tuple(t.condition for t in self._fail_if),
            on_failure=self._fail_if[0].target if self._fail_if else None,
            stores=tuple(self._stores),
            run=self._run,
            pos=self.pos,
        )
