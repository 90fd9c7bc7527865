"""A state's exits (runtime.transitions): guards before transitions, transitions in the order
written, then the timeout; the detectors updated every tick and reset on entry."""

from __future__ import annotations

import dataclasses
from functools import cache

import numpy as np

from dsl.expression_parser import parse_expression
from runtime.signal_buffer import SignalBuffer
from runtime.transitions import StateExits
from solver.compile import CompiledState, compile_task
from tests.runtime.tasks import probe_task

SLOT = (np.array([0.5, 0.0, 0.1]), np.eye(3))
T = 0.001


@cache
def _down() -> CompiledState:
    """The probe task's compiled state 'down' (its law is all StateExits does not read)."""
    compiled = compile_task(probe_task(), {"slot": SLOT})
    return compiled.states[compiled.state_index("down")]


def _exits(transitions: tuple[tuple[str, int], ...] = (), fail_if: tuple[str, ...] = (),
           timeout_s: float | None = None) -> tuple[StateExits, SignalBuffer]:
    """StateExits of 'down' with these exits (targets: state indices 7, 8, ...; a guard
    leads to 9, the timeout to 5) over outputs x, z."""
    st = dataclasses.replace(
        _down(), transitions=tuple((parse_expression(t), k) for t, k in transitions),
        fail_if=tuple(parse_expression(g) for g in fail_if), on_failure=9 if fail_if else None,
        timeout_s=timeout_s, timeout_target=5 if timeout_s is not None else None)
    signals = SignalBuffer(("x", "z"), (False, False), y=np.zeros(2), f_y=np.zeros(2),
                           y_ref=np.zeros(2))
    return StateExits(st, signals, T, {}), signals


def test_nothing_holds_the_state_goes_on() -> None:
    exits, _ = _exits((("z > 1 mm", 7),), ("Fz > 5 N",), timeout_s=2.0)
    exits.enter()
    assert exits.fire() is None


def test_a_guard_wins_over_a_transition_that_holds_too() -> None:
    exits, s = _exits((("Fz > 1 N", 7),), ("Fz > 2 N",))
    exits.enter()
    s.f_y[1] = 1.5
    target, text, readings, transition = exits.fire()  # type: ignore[misc]
    assert (target, text, transition) == (7, "Fz > 1 N", 0)
    assert [v for _, v in readings] == [1.5]  # what the transition compared, at the switch
    s.f_y[1] = 3.0
    assert exits.fire() == (9, "fail_if Fz > 2 N", exits.guards[0].read(), None)


def test_the_first_transition_written_that_holds_is_taken() -> None:
    exits, s = _exits((("x > 1 mm", 7), ("z > 1 mm", 8), ("z > 0.5 mm", 6)))
    exits.enter()
    s.y[:] = [0.0, 0.002]
    hit = exits.fire()
    assert hit is not None and hit[0] == 8 and hit[3] == 1
    s.y[0] = 0.002
    hit = exits.fire()
    assert hit is not None and hit[0] == 7 and hit[3] == 0


def test_the_timeout_is_taken_at_its_time_in_state_after_the_conditions() -> None:
    exits, s = _exits((("z > 1 mm", 7),), timeout_s=0.5)
    exits.enter()
    s.clock[1] = 0.4999
    assert exits.fire() is None
    s.clock[1] = 0.5
    assert exits.fire() == (5, "timeout 0.5 s", (), None)
    s.y[1] = 0.002  # a condition that holds at the timeout's tick wins
    hit = exits.fire()
    assert hit is not None and hit[0] == 7


def test_detectors_are_updated_by_fire_and_start_afresh_on_entry() -> None:
    """snap(Fz, 2 N, 5 ms): a drop of 3 N within the window fires; after enter() the drop
    from before the entry is forgotten."""
    exits, s = _exits((("snap(Fz, 2 N, 5 ms)", 7),))
    exits.enter()
    s.f_y[1] = 4.0
    assert exits.fire() is None
    s.f_y[1] = 1.0
    hit = exits.fire()
    assert hit is not None and hit[0] == 7
    exits.enter()
    assert exits.fire() is None  # 1 N is the only value the detector has seen since
