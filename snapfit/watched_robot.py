"""A robot seen by a watcher: the Robot protocol passed through, a callback after each step.

``run --video`` and ``run --view`` watch a run through this: the runtime drives the
wrapper like any robot; after every control period the watcher is told the time and may
render the simulator's state. Nothing the runtime reads changes.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Protocol

from runtime.robot import FloatArray, Robot

if TYPE_CHECKING:
    from dsl.model import Task
    from runtime.executor import RunOptions
    from snapfit.episode import Episode


class WatchedRobot:
    """``inner`` through the Robot protocol; ``after_step(t_s)`` after each ``step``."""

    def __init__(self, inner: Robot, after_step: Callable[[float], None]) -> None:
        self._inner = inner
        self._after_step = after_step

    @property
    def control_period_s(self) -> float:
        return self._inner.control_period_s

    @property
    def n_joints(self) -> int:
        return self._inner.n_joints

    @property
    def time_s(self) -> float:
        return self._inner.time_s

    def joint_positions(self) -> FloatArray:
        return self._inner.joint_positions()

    def joint_velocities(self) -> FloatArray:
        return self._inner.joint_velocities()

    def flange_position(self) -> FloatArray:
        return self._inner.flange_position()

    def flange_rotation(self) -> FloatArray:
        return self._inner.flange_rotation()

    def flange_jacobian(self) -> FloatArray:
        return self._inner.flange_jacobian()

    def wrench(self) -> FloatArray:
        return self._inner.wrench()

    def wrench_raw(self) -> FloatArray:
        return self._inner.wrench_raw()

    def command_joint_velocities(self, qdot_rad_s: FloatArray) -> None:
        self._inner.command_joint_velocities(qdot_rad_s)

    def joint_limits(self) -> tuple[FloatArray, FloatArray]:
        return self._inner.joint_limits()

    def effective_mass_kg(self, direction: FloatArray) -> float:
        return self._inner.effective_mass_kg(direction)

    @property
    def contact_stiffness_n_m(self) -> float:
        return self._inner.contact_stiffness_n_m

    def step(self) -> None:
        self._inner.step()
        self._after_step(self._inner.time_s)

    def stop(self) -> None:
        self._inner.stop()


class Watcher(Protocol):
    """Something that watches a run: ``--video``'s recorder, ``--view``'s viewer."""

    def attach(self, task: Task, ep: Episode, options: RunOptions) -> Robot:
        """Before the run: set up, and return the robot the runtime is to drive."""
        ...

    def close(self) -> None:
        """After the run, whatever its end: finish and free what ``attach`` opened."""
        ...
