"""Stored values at run time: each state's ``store`` statements, compiled once.

On entering a state its entry stores are kept; when a transition (or a guard or a
timeout) leaves it, its exit stores are kept, with the values of the tick on which that
transition fired. The values live in ``SignalBuffer.stored``, so conditions and setpoints
read them as signals; the trace has a column per stored value and the summary its last
value (``stored``).
"""

from __future__ import annotations

from collections.abc import Callable

from dsl import model as m
from runtime.conditions import compile_value
from runtime.signal_buffer import SignalBuffer

Keep = Callable[[], None]


def stored_names(task: m.Task) -> tuple[str, ...]:
    """Every stored value's name, in the order the states first keep it."""
    names: list[str] = []
    for state in task.states.values():
        names += [st.name for st in state.stores if st.name not in names]
    return tuple(names)


class StateStores:
    """The entry and exit stores of one state."""

    def __init__(self, state: m.State | None, signals: SignalBuffer, period_s: float) -> None:
        self.entry: list[Keep] = []
        self.exit: list[Keep] = []
        for st in state.stores if state is not None else ():
            keep = self._keep(signals.stored_names.index(st.name),
                              compile_value(st.expr, signals, period_s), signals)
            (self.exit if st.when == "exit" else self.entry).append(keep)

    @staticmethod
    def _keep(i: int, value: Callable[[], float], signals: SignalBuffer) -> Keep:
        stored = signals.stored

        def keep() -> None:
            stored[i] = value()
        return keep
