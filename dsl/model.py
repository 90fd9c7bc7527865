"""The task model: one validated, frozen description of an assembly task.

Both front ends (``dsl.yaml.front`` for YAML, ``dsl.text.front`` for the compact ``.task``
syntax) and the library API build these objects; everything downstream (solver, runtime,
CLI) reads only them. Every node keeps its source position in ``pos`` (excluded from JSON
and from equality, so a task parsed from YAML equals the same task parsed from ``.task``).

All quantities are SI floats, their unit in the field name: ``_m``, ``_rad``, ``_s``,
``_n`` (newton), ``_nm`` (newton metre), ``_per_s``. Quantities whose unit depends on the
output they act on (a setpoint is metres for ``z`` but radians for ``psi``) are plain
``_si`` floats, checked against the output's dimension by ``dsl.checks``.

Each quantity field carries a :class:`dsl.fields.Q` in its ``Annotated`` metadata: its
dimension, its key in both task syntaxes, its noun in messages and its range. That entry is
the one table the readers, writers, schema, checks and builder derive from (see
``dsl.fields`` and docs/architecture.md, "Adding a keyed quantity").

The top-level :class:`Task` mirrors the file's sections. New sections (estimators,
detectors, task elements, trees) are added as new optional fields; the front ends map a
section name to a field, so an old file stays valid.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Annotated, Any, ClassVar, Literal, Union

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    SerializerFunctionWrapHandler,
    field_serializer,
    field_validator,
    model_serializer,
    model_validator,
)

from dsl import units as u
from dsl.errors import SourcePos
from dsl.expression_tree import Expr
from dsl.fields import PHYSICS_STEP_S, Q, Sourced
from dsl.presets import apply_preset
from dsl.source_map import SourceMap

_DEG = math.pi / 180.0


class Node(BaseModel):
    """Base of every task-model node: frozen, unknown fields rejected, source position kept.

    ``param_exprs``: the parameter expression each parameterised quantity field was written
    as (field -> text such as ``"push_force + 5 N"``; a list element: ``"home_q_rad[2]"``);
    the field itself holds the folded SI value, which is all the runtime reads. Readers
    and the builder hand such a value in as a :class:`dsl.fields.Sourced` float, which is
    recorded here; the writers write the text back (see docs/architecture.md,
    "Parameters"). Omitted from JSON when empty, so a task without parameters keeps its
    golden form.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")
    pos: SourcePos | None = Field(default=None, exclude=True, repr=False)
    param_exprs: dict[str, str] = Field(default_factory=dict, repr=False)
    _omit_if_empty: ClassVar[tuple[str, ...]] = ("param_exprs",)

    @model_validator(mode="before")
    @classmethod
    def _record_sources(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            return data
        found: dict[str, str] = {}
        plain: dict[str, Any] = {}
        for key, value in data.items():
            if isinstance(value, Sourced):
                found[key] = value.source
                plain[key] = float(value)
            elif isinstance(value, tuple) and any(isinstance(v, Sourced) for v in value):
                found.update({f"{key}[{i}]": v.source for i, v in enumerate(value)
                              if isinstance(v, Sourced)})
                plain[key] = tuple(float(v) if isinstance(v, Sourced) else v for v in value)
        if not found:
            return data
        # Sorted, so that the JSON of one task does not depend on the order it was read in.
        merged = {**data.get("param_exprs", {}), **found}
        return {**data, **plain, "param_exprs": dict(sorted(merged.items()))}

    @model_serializer(mode="wrap")
    def _omit_empty(self, handler: SerializerFunctionWrapHandler) -> Any:
        data = handler(self)
        if isinstance(data, dict):
            for key in self._omit_if_empty:
                if key in data and not data[key]:
                    del data[key]
            if "param_exprs" in data:  # after the values it explains
                data["param_exprs"] = data.pop("param_exprs")
        return data

    def src(self, field: str) -> str | None:
        """The parameter expression ``field`` was written as, or None (a plain value)."""
        return self.param_exprs.get(field)

    def __eq__(self, other: object) -> bool:
        if type(self) is not type(other):
            return NotImplemented
        assert isinstance(other, Node)
        return self.model_dump(mode="json") == other.model_dump(mode="json")

    def __hash__(self) -> int:
        return hash(self.model_dump_json())


# --- robot -------------------------------------------------------------------------------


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


# --- scene -------------------------------------------------------------------------------


class Distribution(Node):
    """A declared uncertainty: ``uniform (lo, hi)``, ``normal (mean, std)`` or ``fixed (v,)``.

    ``params_si`` are SI values; ``dims`` the dimension of the quantity (see ``dsl.units``).
    """

    kind: Literal["uniform", "normal", "fixed"]
    params_si: Annotated[tuple[float, ...], Q(None, "params", "a distribution parameter")]
    dims: tuple[int, int, int, int] = (0, 0, 0, 0)

    @model_validator(mode="after")
    def _sane(self) -> Distribution:
        n = {"uniform": 2, "normal": 2, "fixed": 1}[self.kind]
        if len(self.params_si) != n:
            raise ValueError(f"{self.kind} takes {n} value(s), got {len(self.params_si)}")
        if self.kind == "uniform" and self.params_si[0] > self.params_si[1]:
            raise ValueError("uniform(lo, hi) needs lo <= hi")
        if self.kind == "normal" and self.params_si[1] < 0:
            raise ValueError("normal(mean, std) needs std >= 0")
        bound = _UNCERTAINTY_BOUND_SI.get(self.dims, _ANY_UNCERTAINTY_BOUND_SI)
        for v in self.params_si:
            if abs(v) > bound:  # the readers have refused non-finite values already
                what = _UNCERTAINTY_NOUN.get(self.dims, "an uncertainty")
                raise ValueError(
                    f"{u.format_quantity(v, self.dims)} is out of range; {what} is between "
                    f"{u.format_quantity(-bound, self.dims)} and "
                    f"{u.format_quantity(bound, self.dims)}")
        return self


# How far a declared uncertainty may reach (each parameter, SI): a part is off by mm or
# degrees, never by kilometres; a bound keeps a sampled pose inside what the simulator can
# integrate (1e308 mm put the box where MuJoCo's state overflows).
_UNCERTAINTY_BOUND_SI: dict[tuple[int, int, int, int], float] = {u.LENGTH: 1.0, u.ANGLE: math.pi}
_ANY_UNCERTAINTY_BOUND_SI = 1e6
_UNCERTAINTY_NOUN = {u.LENGTH: "an uncertainty of a length", u.ANGLE: "an uncertainty of an angle"}


class SensorSpec(Node):
    """The wrist force/torque sensor as the runtime sees it.

    ``force_range_n`` / ``torque_range_nm``: each axis of the reading (in the sensor's
    axes, tool weight included, as a strain-gauge channel sees it) clips at +-range (None:
    no saturation). ``force_drift_n_per_s`` / ``torque_drift_nm_per_s``: the bias is a
    random walk whose RMS change over one second is this (after t seconds,
    drift * sqrt(t / 1 s)). ``sample_period_s``: a new reading every this long, held in
    between. ``latency_s``: how old a reading is when the controller gets it (beyond the
    one physics step every sensed quantity lags). ``preset``: a sensor of
    ``dsl.presets.SENSOR_PRESETS`` whose datasheet figures fill the fields the task does
    not give.
    """

    preset: str | None = None

    @model_validator(mode="before")
    @classmethod
    def _sensor_preset(cls, data: Any) -> Any:
        return apply_preset("SensorSpec", data)

    # 0 is "no filter" to the language; the simulated sensor wants at least one physics
    # step (sim.robot refuses less), a refusal of that robot, not of the task.
    filter_window_s: Annotated[float, Q(
        u.TIME, "filter", "a filter window", least=0, upto=1.0, renamed=("filter_window",),
        doc="the moving-average window of the wrench")]
    noise_force_n: Annotated[float, Q(
        u.FORCE, "force_noise", "a force noise", least=0, upto=10.0, renamed=("noise_force",),
        doc="the standard deviation of the force noise")] = 0.0
    noise_torque_nm: Annotated[float, Q(
        u.TORQUE, "torque_noise", "a torque noise", least=0, upto=1.0,
        renamed=("noise_torque",), doc="the standard deviation of the torque noise")] = 0.0
    force_range_n: Annotated[float | None, Q(
        u.FORCE, "force_range", "a force range", above=0, upto=10_000.0,
        doc="the force at which each axis of the sensor saturates")] = None
    torque_range_nm: Annotated[float | None, Q(
        u.TORQUE, "torque_range", "a torque range", above=0, upto=1000.0,
        doc="the torque at which each axis of the sensor saturates")] = None
    force_drift_n_per_s: Annotated[float, Q(
        u.FORCE_RATE, "force_drift", "a force drift", least=0, upto=10.0,
        doc="the RMS change of the force bias over one second (a random walk)")] = 0.0
    torque_drift_nm_per_s: Annotated[float, Q(
        u.TORQUE_RATE, "torque_drift", "a torque drift", least=0, upto=1.0,
        doc="the RMS change of the torque bias over one second (a random walk)")] = 0.0
    sample_period_s: Annotated[float, Q(
        u.TIME, "sample_period", "a sample period", least=PHYSICS_STEP_S, upto=0.1,
        step=PHYSICS_STEP_S, doc="the time between two readings of the sensor (1 ms is "
        "1 kHz), a whole number of physics steps")] = PHYSICS_STEP_S
    latency_s: Annotated[float, Q(
        u.TIME, "latency", "a sensor latency", least=0, upto=0.1, step=PHYSICS_STEP_S,
        doc="the age of a reading when it reaches the controller, a whole number of "
        "physics steps")] = 0.0


class SceneSpec(Node):
    """A built-in scene with its parameters and the uncertainties sampled per episode."""

    name: str
    params: dict[str, int | float | str] = Field(default_factory=dict)
    uncertainties: dict[str, Distribution] = Field(default_factory=dict)
    sensor: SensorSpec


# --- frames and chains -------------------------------------------------------------------


class FrameSpec(Node):
    """An object frame: where its pose comes from (``scene`` or ``robot``) and its name there.

    ``scene`` frames are the scene's NOMINAL poses (the runtime never sees the sampled truth);
    ``robot`` frames are sites of the robot model, measured through its kinematics.
    """

    source: Literal["scene", "robot"]
    ref: str


class AxisCoord(Node):
    """One translated axis of a ``translate`` link: ``coord`` moves along ``axis``."""

    axis: Literal["x", "y", "z"]
    coord: str
    sign: Literal[1, -1] = 1


class Translate(Node):
    """Translation along one to three axes of the current frame, one coordinate per axis."""

    kind: Literal["translate"] = "translate"
    axes: tuple[AxisCoord, ...]
    uncertain: bool = False


class RotateZYX(Node):
    """ZYX Euler rotation ``Rz(phi) Ry(theta) Rx(psi)``; singular at ``theta = +-90 deg``."""

    kind: Literal["rotate_zyx"] = "rotate_zyx"
    coords: tuple[str, str, str]
    uncertain: bool = False


class Fixed(Node):
    """A constant transform: translation [m], then rotation ``Rz(yaw) Ry(pitch) Rx(roll)``."""

    kind: Literal["fixed"] = "fixed"
    xyz_m: Annotated[tuple[float, float, float],
                     Q(u.LENGTH, "xyz", "a translation", least=-10.0, upto=10.0)] = (0.0, 0.0, 0.0)
    rpy_rad: Annotated[tuple[float, float, float],
                       Q(u.ANGLE, "rpy", "a rotation", least=-2 * math.pi,
                         upto=2 * math.pi)] = (0.0, 0.0, 0.0)


Transform = Annotated[Union[Translate, RotateZYX, Fixed], Field(discriminator="kind")]  # noqa: UP007


class Chain(Node):
    """A kinematic chain ``o1 -> f1 -> f2 -> o2`` closing the loop robot - object.

    ``o1_f1``, ``f1_f2`` and ``f2_o2`` are the three links, each a sequence of transforms
    applied left to right. Coordinates of ``uncertain`` transforms are uncertainty
    coordinates; all others are feature coordinates (6 in all for a 6-DOF chain).
    """

    o1: str
    f1: str
    f2: str
    o2: str
    o1_f1: tuple[Transform, ...]
    f1_f2: tuple[Transform, ...]
    f2_o2: tuple[Transform, ...]

    def transforms(self) -> tuple[Transform, ...]:
        return self.o1_f1 + self.f1_f2 + self.f2_o2

    def feature_coords(self) -> tuple[str, ...]:
        return tuple(c for t in self.transforms() if not getattr(t, "uncertain", False)
                     for c in _coords_of(t))

    def uncertainty_coords(self) -> tuple[str, ...]:
        return tuple(c for t in self.transforms() if getattr(t, "uncertain", False)
                     for c in _coords_of(t))


def _coords_of(t: Transform) -> tuple[str, ...]:
    if isinstance(t, Translate):
        return tuple(a.coord for a in t.axes)
    if isinstance(t, RotateZYX):
        return t.coords
    return ()


def coord_is_angle(chain: Chain, coord: str) -> bool:
    """True when ``coord`` is an Euler angle of ``chain`` (else it is a length)."""
    return any(isinstance(t, RotateZYX) and coord in t.coords for t in chain.transforms())


class Output(Node):
    """A controlled output: a feature coordinate or an expression of feature coordinates."""

    expr: Expr

    @field_serializer("expr")
    def _expr_text(self, expr: Expr) -> str:
        return expr.to_text()


# --- states ------------------------------------------------------------------------------


# Gains shared by several fields: a position gain [1/s]; a force or torque gain, whose
# dimension is the output's (m/s/N on a length, rad/s/(N m) on an angle).
_POSITION_GAIN = Q(u.RATE, "gain", "a position gain", above=0, upto=1000.0)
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
    setpoint_si: Annotated[float, Q(None, "position", "a position setpoint")]
    relative: bool = False
    gain_per_s: Annotated[float | None, _POSITION_GAIN] = None


class HoldMode(Node):
    """Position control to the value the output had when the state was entered."""

    mode: Literal["hold"] = "hold"
    gain_per_s: Annotated[float | None, _POSITION_GAIN] = None


class VelocityMode(_Varying):
    """``ydot_d = velocity``: the search direction of a guarded motion.

    ``profile``: a learned approach model file (``profile "models/approach.json"``; relative
    to the task file's folder) whose profile for this state moves the output fast until it
    passes the model's edge, then at ``velocity`` (runtime/profiles.py, docs/approach.md).
    ``profile_pos``: where the path is written, for the errors about the file.
    """

    mode: Literal["velocity"] = "velocity"
    velocity_si: Annotated[float, Q(None, "velocity", "a velocity setpoint")]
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
    setpoint_si: Annotated[float, Q(None, "force", "a force setpoint")]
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
    gain_per_s: Annotated[float | None, _POSITION_GAIN] = None


class WiggleMode(Node):
    """A sinusoidal oscillation around the entry value: ``y_ref = y0 + amplitude *
    sin(2 pi frequency t)``, position control with the rate fed forward."""

    mode: Literal["wiggle"] = "wiggle"
    amplitude_si: Annotated[float, Q(None, "wiggle", "a wiggle amplitude", above=0)]
    frequency_hz: Annotated[float, Q(u.RATE, "frequency", "a wiggle frequency", above=0,
                                     upto=100.0, doc="how many oscillations per second")]
    gain_per_s: Annotated[float | None, _POSITION_GAIN] = None


Constraint = Annotated[
    Union[PositionMode, HoldMode, VelocityMode, ForceMode, CompliantMode,  # noqa: UP007
          SpiralMode, WiggleMode],
    Field(discriminator="mode"),
]


class Transition(Node):
    """``until <condition> -> <target>``: checked every tick, in the order written."""

    condition: Expr
    target: str

    @field_serializer("condition")
    def _cond_text(self, cond: Expr) -> str:
        return cond.to_text()


class Timeout(Node):
    """Leave for ``target`` when the state has lasted ``after_s`` [s]."""

    after_s: Annotated[float, Q(u.TIME, "after", "a timeout", above=0, upto=86_400.0)]
    target: str


class Store(Node):
    """``store NAME = EXPR``: keep the value of ``expr`` when the state is entered
    (``when="entry"``) or when a transition leaves it (``"exit"``); ``NAME`` is then a
    signal of the task, read by later setpoints and conditions (docs/language.md,
    "Stored values"). Before its first capture it is NaN (every comparison false)."""

    name: str
    expr: Expr
    when: Literal["entry", "exit"] = "entry"

    @field_serializer("expr")
    def _expr_text(self, expr: Expr) -> str:
        return expr.to_text()
class ElementRun(Node):
    """``run ELEMENT -> TARGET``: the state runs a task element (``dsl.elements``) and
    leaves for ``target`` when the element ends (its step, or a stop threshold)."""

    element: str
    target: str


class State(Node):
    """One state of the machine: a constraint per output, its exits, its failure handling.

    ``fail_if`` conditions are guards: when one holds, the state leaves for ``on_failure``.
    Outputs without a constraint are free (left to the damped least squares). ``stores``:
    the values kept on entry or exit (:class:`Store`).
    """

    description: str = ""
    constraints: dict[str, Constraint] = Field(default_factory=dict)
    transitions: tuple[Transition, ...] = ()
    timeout: Timeout | None = None
    fail_if: tuple[Expr, ...] = ()
    on_failure: str | None = None
    stores: tuple[Store, ...] = ()
    # Omitted from JSON when None, so a state without an element keeps its golden form.
    run: ElementRun | None = None
    _omit_if_empty: ClassVar[tuple[str, ...]] = ("param_exprs", "stores", "run")

    @field_serializer("fail_if")
    def _fail_text(self, conds: tuple[Expr, ...]) -> list[str]:
        return [c.to_text() for c in conds]


class Defaults(Node):
    """The one table of gains used where a constraint does not name its own."""

    position_gain_per_s: Annotated[float, replace(
        _POSITION_GAIN, key="position_gain", doc="the gain of position and hold control")]
    force_gain_m_per_s_n: Annotated[float, Q(
        u.FORCE_GAIN, "force_gain", "a force gain", above=0, upto=1.0,
        doc="the gain of force and compliant control on a length output")]
    torque_gain_rad_per_s_nm: Annotated[float, Q(
        u.TORQUE_GAIN, "torque_gain", "a torque gain", above=0, upto=100.0,
        doc="the gain of force and compliant control on an angle output")]
    damping: Annotated[float, Q(
        u.DIMENSIONLESS, "damping", "the damping", least=0, upto=1.0,
        doc="the damping of the weighted least squares")] = 1e-4


class Param(Node):
    """A parameter: a named constant of the task, ``param push_force = 25 N``.

    ``text`` is its value as written (a quantity, or an expression of earlier parameters:
    ``push_force + 5 N``); ``value_si`` the folded SI value and ``dims`` its dimension.
    """

    text: str
    # Its dimension is its own (``dims``): only finiteness is checked here.
    value_si: Annotated[float, Q(None, "value", "a parameter value")]
    dims: tuple[int, int, int, int] = (0, 0, 0, 0)


class Task(Node):
    """A whole task file. Keys mirror the file's top-level sections.

    ``params`` are declared in file order; every use of one is folded to its SI value in
    the field that uses it (which keeps the name in ``param_exprs``).
    """

    task: str
    version: int = 1
    description: str = ""
    params: dict[str, Param] = Field(default_factory=dict)
    _omit_if_empty: ClassVar[tuple[str, ...]] = ("param_exprs", "params")
    robot: RobotSpec
    scene: SceneSpec
    frames: dict[str, FrameSpec]
    chains: dict[str, Chain]
    outputs: dict[str, Output]
    defaults: Defaults
    initial: str
    final: dict[str, Literal["success", "failure"]]
    states: dict[str, State]
    estimators: dict[str, Estimator] = Field(default_factory=dict)
    elements: dict[str, Element] = Field(default_factory=dict)
    tree: TaskTree | None = None
    # Where each key path is written, as the loader read it (dsl.source_map): no part of
    # the task (not in its JSON, so not in its equality), kept for the errors found later.
    _source: SourceMap | None = PrivateAttr(default=None)

    @property
    def source_map(self) -> SourceMap | None:
        """The source map of the text this task was loaded from (None: built in code)."""
        return self._source

    def with_source_map(self, source: SourceMap) -> Task:
        """This task, keeping ``source`` as its :attr:`source_map`."""
        self._source = source  # a private attribute: settable though the model is frozen
        return self

    def to_json_dict(self) -> dict[str, Any]:
        """The model as plain JSON data, without source positions (the golden format).

        Optional sections left empty are left out, as a file that does not write them."""
        empty = {k for k in ("estimators", "elements") if not getattr(self, k)}
        if self.tree is None:
            empty.add("tree")
        return self.model_dump(mode="json", exclude=empty or None)


# Imported last: dsl.estimators, dsl.elements and dsl.trees build on Node above.
from dsl.elements import Element  # noqa: E402
from dsl.estimators import Estimator  # noqa: E402
from dsl.trees import TaskTree  # noqa: E402

Task.model_rebuild()
