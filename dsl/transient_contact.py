"""ISO/TS 15066's transient-contact model: the impact of an arm meeting a contact.

An arm whose effective mass at the tool along the motion is ``m`` [kg] hitting a contact
of stiffness ``k`` [N/m] at speed ``v`` [m/s] peaks at

    F = v sqrt(m k)

The one statement of the formula, its inverse for the speed and for the stiffness: the
runtime's impact-speed caps (:mod:`runtime.impact`) hold a speed to ``F_max / sqrt(m k)``,
and the approach learner (:mod:`learn.approach`) bounds its fast speed the same way and
measures ``k`` from a press at a known speed. It sits in ``dsl``, the one layer both may
import (pyproject.toml's import-linter contracts: learn imports only dsl).
"""

from __future__ import annotations

import math


def impact_force_n(speed_m_s: float, mass_kg: float, stiffness_n_m: float) -> float:
    """The peak force [N] of a contact hit at ``speed_m_s``: ``|v| sqrt(m k)``."""
    return abs(speed_m_s) * math.sqrt(mass_kg * stiffness_n_m)


def capped_speed_m_s(force_limit_n: float, mass_kg: float, stiffness_n_m: float) -> float:
    """The fastest approach [m/s] whose impact stays at ``force_limit_n``: ``F / sqrt(m k)``
    (unbounded for a contact of no stiffness)."""
    if stiffness_n_m <= 0.0:
        return math.inf
    return force_limit_n / math.sqrt(mass_kg * stiffness_n_m)


def stiffness_from_impact(force_n: float, speed_m_s: float, mass_kg: float) -> float:
    """The stiffness [N/m] a peak ``force_n`` at ``speed_m_s`` shows: ``(F / v)^2 / m``."""
    return (force_n / abs(speed_m_s)) ** 2 / mass_kg


__all__ = ["capped_speed_m_s", "impact_force_n", "stiffness_from_impact"]
