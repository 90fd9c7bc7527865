"""The tick reads a ``WritesReadings`` robot in place, and a plain ``Robot`` by copies: the
same run, bit for bit (runtime.robot, runtime.executor)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

import dsl
from runtime.executor import Executor, run
from runtime.robot import WritesReadings
from runtime.run_options import RunOptions
from sim import MujocoRobot
from snapfit.episode import build_episode
from snapfit.runner import compile_for_scene

TASK = Path(__file__).parents[2] / "tasks" / "estop_button.yaml"


class CopiedReadings:
    """The simulated robot seen through the plain protocol only (no ``write_readings_into``):
    the executor copies its readings every tick."""

    def __init__(self, robot: MujocoRobot) -> None:
        self._robot = robot

    def __getattr__(self, name: str) -> Any:
        if name == "write_readings_into":
            raise AttributeError(name)
        return getattr(self._robot, name)

    # Properties of the protocol, which __getattr__ would not be asked for by isinstance.
    @property
    def control_period_s(self) -> float:
        return self._robot.control_period_s

    @property
    def n_joints(self) -> int:
        return self._robot.n_joints

    @property
    def time_s(self) -> float:
        return self._robot.time_s

    @property
    def contact_stiffness_n_m(self) -> float:
        return self._robot.contact_stiffness_n_m


def test_a_run_read_in_place_is_the_run_read_by_copies() -> None:
    compiled = compile_for_scene(dsl.load(TASK))
    in_place = build_episode(compiled.task, 4).robot
    copied = CopiedReadings(build_episode(compiled.task, 4).robot)
    assert isinstance(in_place, WritesReadings) and not isinstance(copied, WritesReadings)
    a = run(compiled, in_place, RunOptions())
    b = run(compiled, copied, RunOptions())  # type: ignore[arg-type]
    assert a.success and b.success
    assert a.cycle_time_s == b.cycle_time_s
    assert np.array_equal(a.trace.table(), b.trace.table())


def test_the_tick_reads_the_robots_readings_where_the_robot_writes_them() -> None:
    compiled = compile_for_scene(dsl.load(TASK))
    robot = build_episode(compiled.task, 0).robot
    ex = Executor(compiled, robot, RunOptions())
    ex.setup()
    assert robot.flange_position() is ex.in_p and robot.wrench() is ex.in_w
    assert robot.flange_jacobian() is ex.tick.in_jq6
