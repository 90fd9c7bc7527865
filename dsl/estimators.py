"""Estimators of uncertainty coordinates: the task model's ``estimators`` section.

An estimator names one uncertainty coordinate of a chain (``z_u``, the grasp offset) and
the states in which it runs. In those states the runtime updates a scalar Kalman filter
(``runtime.estimator``) every control period; its estimate is the value of the coordinate
that the chain uses, in every state, from the first tick on.

The filter's model (docs/language.md, "Estimators"): the coordinate is a random walk,
``s(k+1) = s(k) + w``, ``w ~ N(0, process_noise^2)`` per control period; the measurement
is the flange's velocity across the coordinate's axis while the tool turns about its tip,
``m = C s + n``, ``n ~ N(0, measurement_noise^2)``, with ``C`` the turning rate (see
``runtime.estimator`` for how ``m`` and ``C`` come from the chain).

Quantities are SI, their unit in the field name (see ``dsl.model``).
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from dsl import units as u
from dsl.fields import Q
from dsl.node import Node


class Estimator(Node):
    """A scalar Kalman filter on one uncertainty coordinate (a length).

    ``process_noise_m``: std of the coordinate's random walk per control period [m] (the
    filter's ``Q`` is its square); ``measurement_noise_m_s``: std of the velocity
    measurement [m/s] (``R`` is its square); ``initial_m`` and ``initial_std_m``: the guess
    before any measurement and its std [m] (``P(0)`` is its square); ``states``: where the
    filter updates (elsewhere it keeps its estimate).
    """

    coordinate: str
    process_noise_m: Annotated[float, Q(
        u.LENGTH, "process_noise", "an estimator's process noise", above=0, upto=1.0,
        doc="std of the coordinate's random walk per control period (Q is its square)")]
    measurement_noise_m_s: Annotated[float, Q(
        u.VELOCITY, "measurement_noise", "an estimator's measurement noise", above=0,
        upto=10.0, doc="std of the sideways-velocity measurement (R is its square)")]
    initial_m: Annotated[float, Q(
        u.LENGTH, "initial", "an estimator's initial guess", least=-1.0, upto=1.0,
        doc="the coordinate's value before any measurement")] = 0.0
    initial_std_m: Annotated[float, Q(
        u.LENGTH, "initial_std", "an estimator's initial std", above=0, upto=1.0,
        doc="the std of the initial guess (P(0) is its square)")]
    states: tuple[str, ...] = Field(min_length=1)


__all__ = ["Estimator"]
