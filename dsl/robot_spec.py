"""The ``robot`` section of a task: the arm, how to talk to it, and its safety limits.

All quantities are SI floats, their unit in the field name; each carries its
:class:`dsl.fields.Q` (see ``dsl.model`` and docs/architecture.md, "Adding a keyed
quantity").
"""

from __future__ import annotations

import math
from typing import Annotated, Any

from pydantic import model_validator

from dsl import units as u
from dsl.fields import PHYSICS_STEP_S, Q
from dsl.node import Node
from dsl.presets import apply_preset

_DEG = math.pi / 180.0


class Limits(Node):
    """Safety limits. The run stops the robot when the contact force or torque passes its
    limit; joint rates are scaled down (all together, keeping the direction) to the joint
    speed limit, never stopping the run."""

    max_force_n: Annotated[float, Q(
        u.FORCE, "force", "a force limit", above=0, upto=1000.0, renamed=("max_force",),
        doc="the filtered contact force past which the run stops the robot")]
    max_torque_nm: Annotated[float, Q(
        u.TORQUE, "torque", "a torque limit", above=0, upto=100.0, renamed=("max_torque",),
        doc="the filtered contact torque past which the run stops the robot")]
    # The filtered wrench is what control and conditions read; a hard stop must not wait
    # for a moving average, so the per-tick (unfiltered) wrench is watched as well. A real
    # cell's raw bound is higher than its filtered one (impacts are short); not given, the
    # filtered limit applies to the raw signal too, so no limit is ever silently off.
    max_raw_force_n: Annotated[float | None, Q(
        u.FORCE, "raw_force", "a raw force limit", above=0, upto=10_000.0,
        doc="the unfiltered (per-tick) contact force past which the run stops the robot; "
        "not given: the force limit")] = None
    max_raw_torque_nm: Annotated[float | None, Q(
        u.TORQUE, "raw_torque", "a raw torque limit", above=0, upto=1000.0,
        doc="the unfiltered (per-tick) contact torque past which the run stops the robot; "
        "not given: the torque limit")] = None
    max_joint_speed_rad_s: Annotated[float, Q(
        u.ANGULAR_VELOCITY, "joint_speed", "a joint speed limit", above=0, upto=360 * _DEG,
        renamed=("max_joint_speed",), doc="the fastest joint's speed; joint rates are "
        "scaled down to it")]

    @property
    def raw_force_limit_n(self) -> float:
        """The limit [N] on the unfiltered force: ``raw_force``, or ``force`` if not given."""
        return self.max_force_n if self.max_raw_force_n is None else self.max_raw_force_n

    @property
    def raw_torque_limit_nm(self) -> float:
        """The limit [N m] on the unfiltered torque: ``raw_torque``, or ``torque``."""
        return self.max_torque_nm if self.max_raw_torque_nm is None else self.max_raw_torque_nm


class RobotSpec(Node):
    """The robot: a built-in model or an MJCF file, and how to talk to it.

    ``model`` names a built-in arm (``ur5e`` when neither is given); ``mjcf`` a robot file.
    A robot is one or the other: with ``mjcf``, ``model`` is None.
    """

    model: str | None = "ur5e"
    mjcf: str | None = None
    interface: str | None = None
    """A control interface of ``dsl.presets.INTERFACE_PRESETS`` (``ur_e_series``,
    ``franka_fci``): its period and latency, unless the task gives them."""

    @model_validator(mode="before")
    @classmethod
    def _interface_preset(cls, data: Any) -> Any:
        return apply_preset("RobotSpec", data)

    @model_validator(mode="before")
    @classmethod
    def _model_or_file(cls, data: Any) -> Any:
        if isinstance(data, dict) and data.get("mjcf") is not None:
            if data.get("model") is not None:
                raise ValueError("give either model (a built-in arm) or mjcf (a robot file), "
                                 "not both")
            data = {**data, "model": None}
        return data
    joints: tuple[str, ...] = ()
    """The driven joints, base to flange; empty: the arm's own (the built-in arm's six, or
    an arm file's hinge joints from the base to the flange)."""
    flange: str
    """The flange: a site of the arm, or (arm files) a body whose frame is the flange."""
    ft_sensor: str | None = None
    """The F/T sensor's site; None: the built-in arm's, or one added at an arm file's
    flange."""
    control_period_s: Annotated[float, Q(
        u.TIME, "period", "a control period", least=PHYSICS_STEP_S, upto=0.1,
        step=PHYSICS_STEP_S, renamed=("control_period",),
        doc="the control period (1 ms is 1 kHz), a whole number of physics steps")]
    latency_s: Annotated[float, Q(
        u.TIME, "latency", "a command latency", least=0, upto=0.1, step=PHYSICS_STEP_S,
        doc="how long after it is sent a joint command takes effect (a delay line), a "
        "whole number of physics steps")] = 0.0
    home_q_rad: Annotated[tuple[float, ...] | None,
                          Q(u.ANGLE, "home", "a joint angle", least=-2 * math.pi,
                            upto=2 * math.pi)] = None
    limits: Limits
