"""The ``scene`` section of a task: a built-in scene, its declared uncertainties, the sensor.

All quantities are SI floats, their unit in the field name; each carries its
:class:`dsl.fields.Q` (see ``dsl.model`` and docs/architecture.md, "Adding a keyed
quantity").
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import Field, field_validator, model_validator

from dsl import units as u
from dsl.fields import PHYSICS_STEP_S, Q
from dsl.node import Node
from dsl.presets import apply_preset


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
    # step (sim.ft_sensor refuses less), a refusal of that robot, not of the task.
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

    @field_validator("params", mode="before")
    @classmethod
    def _no_booleans(cls, params: Any) -> Any:
        """A bool (YAML's ``yes``, Python's True) is not the number 1 here: pydantic would
        take it as one for an int."""
        if isinstance(params, dict):
            for key, value in params.items():
                if isinstance(value, bool):
                    raise ValueError(f"scene parameter '{key}' is a number or a name, got "
                                     f"the boolean {value}")
        return params
