"""The physics settings every snapfit scene pins (the project's MuJoCo notes, measured).

One place for the numbers, so the built-in arm, the e-stop scene and the tool agree.

- Contact: a contact's parameters mix those of its two geoms; the notes found these stable
  (``solref`` 5 ms critically damped, a hard ``solimp``, no margin: a margin floats parts
  apart by more than the clearance).
- Options: 1 ms, ``implicitfast``, elliptic cone, ``impratio`` 10. Every other option is
  reset to MuJoCo's default, whatever a robot file sets, and the collision flags are
  stated: ``multiccd`` and ``nativeccd`` on (the 4.x defaults, pinned so a version change
  or a robot file cannot silently alter the snap signature), nothing disabled, nothing
  extra enabled.
- Convex collision tolerance: ``ccd_tolerance`` 1e-8 m, not MuJoCo's 1e-6 m
  (``CCD_TOLERANCE_M``). The peg scene's cylinder meets the slot's boxes through the
  general convex collider; at 1e-6 m its penetration did not converge where the peg's rim
  passed a box's vertex (the foot of a chamfer, a rim's edge), and a contact 0.24 mm deep
  with its normal straight down appeared for one step: a 62 to 91 N single-tick spike of
  the wrist's unfiltered force, which stopped 11 of 500 peg-tree runs on the raw-force
  limit. At 1e-8 m the same 11 seeds run through (their unfiltered peak 32 to 38 N, the
  floor's impact). Box-box contacts (the e-stop scene) do not use it: the e-stop traces
  are bit-identical either way.
"""

from __future__ import annotations

import math

import mujoco

from sim.errors import SimError

CONTACT_SOLREF = (0.005, 1.0)
"""Contact time constant [s] and damping ratio."""

CONTACT_SOLIMP = (0.95, 0.99, 0.0005)
"""Contact impedance: d0, dwidth, width [m]."""

CONTACT_FRICTION = (0.3, 0.005, 0.0001)
"""Sliding, torsional [m] and rolling [m] friction; a scene may override the sliding one."""


def contact_default_xml() -> str:
    """The ``<geom>`` line of a ``<default>`` block with these settings and zero margin."""
    def fmt(values: tuple[float, ...]) -> str:
        return " ".join(f"{v:g}" for v in values)

    return (
        f'<geom solref="{fmt(CONTACT_SOLREF)}" solimp="{fmt(CONTACT_SOLIMP)}" margin="0" '
        f'friction="{fmt(CONTACT_FRICTION)}"/>'
    )


TIMESTEP_S = 0.001
"""Physics timestep [s]."""


def steps_of(duration_s: float, dt: float, what: str, least: int = 0) -> int:
    """``duration_s`` [s] as a whole number, at least ``least``, of timesteps ``dt`` [s] (a
    control period, a delay line's length, a sensor's sample period); :class:`SimError`
    naming ``what`` if it is none (an infinite or NaN duration included)."""
    # round() of an infinite duration would raise OverflowError: refuse it as not whole.
    steps = round(duration_s / dt) if math.isfinite(duration_s / dt) else least - 1
    if steps < least or abs(steps * dt - duration_s) > 1e-9:
        raise SimError(f"{what} = {duration_s} is not a whole number of timesteps ({dt} s)")
    return steps

CCD_TOLERANCE_M = 1e-8
"""Convergence tolerance of the convex collider's penetration depth [m] (module doc)."""

IMPRATIO = 10.0
"""Frictional-to-normal constraint impedance ratio (100 cut creep, 10 is enough here)."""

_OPTION_FIELDS = (
    "ccd_iterations", "ccd_tolerance", "cone", "density", "disableactuator", "disableflags",
    "enableflags", "gravity", "impratio", "integrator", "iterations", "jacobian",
    "ls_iterations", "ls_tolerance", "magnetic", "noslip_iterations", "noslip_tolerance",
    "o_friction", "o_margin", "o_solimp", "o_solref", "sdf_initpoints", "sdf_iterations",
    "sleep_tolerance", "solver", "timestep", "tolerance", "viscosity", "wind",
)
"""Every field of ``MjSpec.option`` (mujoco 4.0): all of them are pinned."""


def pin_options(spec: mujoco.MjSpec) -> None:
    """Set every physics option of ``spec`` to the project's values (see the module doc)."""
    defaults = mujoco.MjSpec().option
    for name in _OPTION_FIELDS:
        setattr(spec.option, name, getattr(defaults, name))
    spec.option.timestep = TIMESTEP_S
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = IMPRATIO
    spec.option.ccd_tolerance = CCD_TOLERANCE_M
    spec.option.disableflags = 0
    spec.option.enableflags = 0
