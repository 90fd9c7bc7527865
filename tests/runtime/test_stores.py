"""Stored values at run time: kept on entry or as a transition fires, read by conditions,
in the trace and the summary."""

from __future__ import annotations

import math

import numpy as np

from dsl.expression_parser import parse_expression
from dsl.model import Store, Transition
from runtime.executor import run
from runtime.run_options import RunOptions
from runtime.run_result import Status
from solver.compile import compile_task
from tests.runtime.fake_robot import FakeRobot
from tests.runtime.tasks import probe_task
from tests.runtime.test_executor import Q0, SLOT


def test_a_value_kept_on_exit_is_read_by_the_next_state() -> None:
    """down keeps z as 'Fz > 3 N' fires (touch_z); press keeps z on entry (press_z, the
    same tick) and ends when the 10 N press has sunk 0.2 mm below touch_z. The trace's
    stored_touch_z column is NaN before the touch and touch_z after; the summary has it."""
    task = probe_task()
    down = task.states["down"].model_copy(update={"stores": (
        Store(name="touch_z", expr=parse_expression("z"), when="exit"),)})
    press = task.states["press"].model_copy(update={
        "stores": (Store(name="press_z", expr=parse_expression("z")),),
        "transitions": (Transition(condition=parse_expression("z < touch_z - 0.2 mm"),
                                   target="done"),)})
    approach = task.states["approach"]
    task = task.model_copy(update={"states": {"approach": approach, "down": down,
                                              "press": press}})
    result = run(compile_task(task, {"slot": SLOT}), FakeRobot(Q0, floor_z_m=0.1),
                 RunOptions())
    assert result.status is Status.SUCCEEDED, result.reason
    assert result.states[2].exit == "z < touch_z - 0.2 mm"
    states = result.trace.column("state")
    z = result.trace.group("y")[:, 2]
    touch = int(np.argmax(states == 2))  # the first row of press
    assert math.isclose(result.stored["touch_z"], result.stored["press_z"])
    assert abs(result.stored["touch_z"] - z[touch - 1]) < 1e-4
    kept = result.trace.column("stored_touch_z")
    assert np.isnan(kept[:touch - 1]).all() and (kept[touch:] == result.stored["touch_z"]).all()
    assert z[-1] < result.stored["touch_z"] - 0.0002
    summary = result.summary()["stored"]
    assert summary["touch_z"] == round(result.stored["touch_z"], 9)
