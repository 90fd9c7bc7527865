"""What ends a state: its guards (``fail_if``), its transitions and its timeout.

Step 4 of the control tick (docs/architecture.md, "The control tick"). The conditions are
compiled to closures once, before the run (runtime.conditions); each tick of a running
state :meth:`StateExits.fire` updates their stateful detectors and returns the first exit
that holds: the guards first, then the transitions in the order written, then the
timeout. Leaving the state (the visit, a tree's routing, entering the next) is the
executor's.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from learn.snap_model import SnapModel
from runtime.conditions import CompiledCondition, StatefulDetector, compile_condition
from runtime.signal_buffer import SignalBuffer
from solver.compile import CompiledState

Exit = tuple[int, str, tuple[tuple[Any, float], ...], int | None]
"""An exit taken: the next state's index, what fired (the condition's text, ``fail_if
...`` or ``timeout ... s``), the values it compared, and the transition's place among the
state's transitions (None: a guard or the timeout)."""


class StateExits:
    """The compiled exits of state ``st``, reading ``signals`` (sampled every ``period_s``
    [s]); ``snap_models``: the models ``snap(model="...")`` names (runtime.snap_models)."""

    def __init__(self, st: CompiledState, signals: SignalBuffer, period_s: float,
                 snap_models: Mapping[str, SnapModel]) -> None:
        self.transitions: list[tuple[CompiledCondition, int]] = [
            (compile_condition(e, signals, period_s, snap_models), target)
            for e, target in st.transitions]
        self.guards: list[CompiledCondition] = [
            compile_condition(e, signals, period_s, snap_models) for e in st.fail_if]
        # Updated in this order: the guards' first, then the transitions' (as written).
        self._detectors: list[StatefulDetector] = [
            d for cc in (*self.guards, *(t for t, _ in self.transitions)) for d in cc.detectors]
        self._clock = signals.clock
        self._on_failure = st.on_failure
        self._timeout_s = st.timeout_s
        self._timeout_target = st.timeout_target

    def enter(self) -> None:
        """On entering the state: every detector starts with no history."""
        for cc, _ in self.transitions:
            for d in cc.detectors:
                d.reset()
        for cc in self.guards:
            for d in cc.detectors:
                d.reset()

    def fire(self) -> Exit | None:
        """This tick's exit, or None: the state goes on."""
        for d in self._detectors:
            d.update()
        for cc in self.guards:
            if cc.fn():
                assert self._on_failure is not None
                return self._on_failure, f"fail_if {cc.text}", cc.read(), None
        for i, (cc, target) in enumerate(self.transitions):
            if cc.fn():
                return target, cc.text, cc.read(), i
        if self._timeout_s is not None and self._clock[1] >= self._timeout_s:
            assert self._timeout_target is not None
            return self._timeout_target, f"timeout {self._timeout_s:g} s", (), None
        return None
