"""The control modes of a state's constraints: ``position``, ``hold``, ``velocity``, ...

Each output of a state is under one mode (a :data:`Constraint`, discriminated by
``mode``), or free. Quantities whose unit depends on the output they act on (a setpoint is
metres for ``z`` but radians for ``psi``) are plain ``_si`` floats, checked against the
output's dimension by ``dsl.checks`` (``dsl.signal_typing.constraint_dims``).
"""

from __future__ import annotations

from typing import Annotated, ClassVar, Literal, Union

from pydantic import Field, field_serializer, field_validator

from dsl import units as u
from dsl.errors import SourcePos
from dsl.expression_tree import Expr
from dsl.fields import Q
from dsl.node import Node

# Gains shared by several fields: a position gain [1/s] (also the default of
# ``dsl.model.Defaults``); a force or torque gain, whose dimension is the output's (m/s/N on
# a length, rad/s/(N m) on an angle).
POSITION_GAIN = Q(u.RATE, "gain", "a position gain", above=0, upto=1000.0)
_EFFORT_GAIN = Q(None, "gain", "a gain", above=0)


class _Varying(Node):
    """A constraint whose setpoint may be an expression of signals, read every tick.

    ``expr``: the setpoint as written when it reads a signal (``1 mm/s * time_in_state``,
    ``wall_y - 2 mm``; see docs/language.md, "Setpoints that change"); the runtime
    evaluates it each tick and the fixed setpoint field holds 0. None: the fixed value.
    """

    expr: Expr | None = None
    _omit_if_empty: ClassVar[tuple[str, ...]] = ("param_exprs", "expr")

    @field_serializer("expr")
    def _expr_text(self, expr: Expr | None) -> str | None:
        return None if expr is None else expr.to_text()


class PositionMode(_Varying):
    """``ydot_d = gain * (setpoint - y)``. ``relative``: setpoint is added to the entry value."""

    mode: Literal["position"] = "position"
    setpoint_si: Annotated[float, Q(None, "position", "a position setpoint",
                                           example="'25 mm' ('10 deg' for an angle)")]
    relative: bool = False
    gain_per_s: Annotated[float | None, POSITION_GAIN] = None


class HoldMode(Node):
    """Position control to the value the output had when the state was entered."""

    mode: Literal["hold"] = "hold"
    gain_per_s: Annotated[float | None, POSITION_GAIN] = None


class VelocityMode(_Varying):
    """``ydot_d = velocity``: the search direction of a guarded motion.

    ``profile``: a learned approach model file (``profile "models/approach.json"``; relative
    to the task file's folder) whose profile for this state moves the output fast until it
    passes the model's edge, then at ``velocity`` (runtime/profiles.py, docs/approach.md).
    ``profile_pos``: where the path is written, for the errors about the file.
    """

    mode: Literal["velocity"] = "velocity"
    velocity_si: Annotated[float, Q(None, "velocity", "a velocity setpoint",
                                           example="'-8 mm/s' ('-10 deg/s' for an angle)")]
    profile: str | None = None
    profile_pos: SourcePos | None = Field(default=None, exclude=True, repr=False)
    _omit_if_empty: ClassVar[tuple[str, ...]] = ("param_exprs", "expr", "profile")

    @field_validator("profile")
    @classmethod
    def _names_a_file(cls, profile: str | None) -> str | None:
        if profile is not None and not profile.strip():
            raise ValueError("the profile names no model file: write the path of an "
                             "approach model, e.g. \"models/approach.json\"")
        return profile


class ForceMode(_Varying):
    """``ydot_d = gain * (F_y - setpoint)``: F_y is the contact force felt along the output.

    F_y > 0 when the environment pushes the tool towards +y, so a positive setpoint presses
    the tool towards -y (pressing down onto a floor is ``Fz = +20 N`` along an up axis).
    """

    mode: Literal["force"] = "force"
    setpoint_si: Annotated[float, Q(None, "force", "a force setpoint",
                                           example="'10 N' ('0.5 N m' for an angle)")]
    gain_si: Annotated[float | None, _EFFORT_GAIN] = None


class CompliantMode(Node):
    """A spring around the entry value: ``ydot_d = gain * (F_y - stiffness * (y - y0))``."""

    mode: Literal["compliant"] = "compliant"
    stiffness_si: Annotated[float, Q(None, "stiffness", "a stiffness", above=0)]
    gain_si: Annotated[float | None, _EFFORT_GAIN] = None


class SpiralMode(Node):
    """A spiral search in the plane of this output and ``partner`` (two length outputs),
    around their entry values: an Archimedean spiral ``r = pitch * angle / 2 pi`` run at
    ``speed`` along the path, out to ``radius``, then round that circle. Both outputs are
    under position control to the moving point, with its velocity fed forward
    (docs/language.md, "Search patterns"). Force is held along the normal by another
    constraint of the state."""

    mode: Literal["spiral"] = "spiral"
    partner: str
    pitch_m: Annotated[float, Q(u.LENGTH, "pitch", "a spiral pitch", above=0, upto=0.1,
                                doc="the distance between two turns of the spiral")]
    speed_m_s: Annotated[float, Q(u.VELOCITY, "speed", "a spiral speed", above=0, upto=0.5,
                                  doc="the speed along the spiral's path")]
    radius_m: Annotated[float, Q(u.LENGTH, "radius", "a spiral radius", above=0, upto=0.5,
                                 doc="the largest radius; the spiral then circles at it")]
    gain_per_s: Annotated[float | None, POSITION_GAIN] = None


class WiggleMode(Node):
    """A sinusoidal oscillation around the entry value: ``y_ref = y0 + amplitude *
    sin(2 pi frequency t)``, position control with the rate fed forward."""

    mode: Literal["wiggle"] = "wiggle"
    amplitude_si: Annotated[float, Q(None, "wiggle", "a wiggle amplitude", above=0)]
    frequency_hz: Annotated[float, Q(u.RATE, "frequency", "a wiggle frequency", above=0,
                                     upto=100.0, doc="how many oscillations per second")]
    gain_per_s: Annotated[float | None, POSITION_GAIN] = None


Constraint = Annotated[
    Union[PositionMode, HoldMode, VelocityMode, ForceMode, CompliantMode,  # noqa: UP007
          SpiralMode, WiggleMode],
    Field(discriminator="mode"),
]
