"""Warnings of ``check`` about the robot's safety limits (``robot.limits``).

A force setpoint above the force or torque limit would stop the run where it is reached;
a limit above what the sensor can read (each axis saturates at its range, so a magnitude
never passes sqrt(3) times it) is a stop that can never fire.
"""

from __future__ import annotations

import math

from dsl.control_modes import ForceMode
from dsl.errors import Diagnostic
from dsl.fields import q_of
from dsl.model import Task
from dsl.robot_spec import Limits
from dsl.signal_typing import output_dims
from dsl.units import ANGLE, LENGTH, format_quantity


def force_limit_diagnostics(task: Task) -> list[Diagnostic]:
    """A warning at each force setpoint above the robot's force or torque limit."""
    found: list[Diagnostic] = []
    dims = output_dims(task)
    lim = task.robot.limits
    for sname, state in task.states.items():
        for out, c in state.constraints.items():
            if not isinstance(c, ForceMode) or dims.get(out) not in (LENGTH, ANGLE):
                continue
            field = "max_torque_nm" if dims[out] == ANGLE else "max_force_n"
            limit, q = getattr(lim, field), q_of(Limits, field)
            key, effort = q.key, q.dims
            assert effort is not None
            if abs(c.setpoint_si) > limit:
                found.append(Diagnostic(
                    f"the force setpoint of '{out}' in state '{sname}' is "
                    f"{format_quantity(c.setpoint_si, effort)}, above robot.limits.{key} "
                    f"{format_quantity(limit, effort)}: the run would stop there", c.pos,
                    key_path=f"states.{sname}.constraints.{out}.force", severity="warning"))
    return found


def sensor_range_diagnostics(task: Task) -> list[Diagnostic]:
    """A force or torque limit the sensor cannot read (each axis saturates at its range,
    so a magnitude never passes sqrt(3) times it) is a stop that can never fire."""
    found: list[Diagnostic] = []
    lim, sensor = task.robot.limits, task.scene.sensor
    for field, rng in (("max_force_n", sensor.force_range_n),
                       ("max_raw_force_n", sensor.force_range_n),
                       ("max_torque_nm", sensor.torque_range_nm),
                       ("max_raw_torque_nm", sensor.torque_range_nm)):
        limit, q = getattr(lim, field), q_of(Limits, field)
        if rng is None or limit is None or limit <= math.sqrt(3.0) * rng:
            continue
        assert q.dims is not None
        rkey = "force_range" if "force" in field else "torque_range"
        found.append(Diagnostic(
            f"robot.limits.{q.key} {format_quantity(limit, q.dims)} is more than the "
            f"sensor can read: scene.sensor.{rkey} {format_quantity(rng, q.dims)} per "
            f"axis reads at most {format_quantity(round(math.sqrt(3.0) * rng, 1), q.dims)}"
            f"; that stop can never fire", lim.pos, key_path=f"robot.limits.{q.key}",
            severity="warning"))
    return found
