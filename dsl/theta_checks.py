"""Warnings of ``check`` where a ZYX ``theta`` can reach its singularity at +-90 deg.

A ``rotate_zyx`` transform's angles are ill-conditioned near ``theta = +-90 deg``. An
output on a theta coordinate is warned of when it can get there: under force or compliant
control, under velocity control without a timeout or with one long enough to come within
:data:`THETA_MARGIN_RAD` of it from the largest position setpoint theta is given, or a
position setpoint within that margin.
"""

from __future__ import annotations

import math

from dsl.chains import RotateZYX
from dsl.control_modes import CompliantMode, ForceMode, PositionMode, VelocityMode
from dsl.errors import Diagnostic, SourcePos
from dsl.expression_tree import Name
from dsl.model import Task
from dsl.units import ANGLE, ANGULAR_VELOCITY, TIME, format_quantity

# A position setpoint this close to +-90 deg makes the ZYX angles ill-conditioned.
THETA_MARGIN_RAD = math.radians(15.0)

def _warning(message: str, key_path: str, pos: SourcePos | None, out: str) -> Diagnostic:
    """The warning with its hint, which names the output on the middle angle (the chain
    may call it anything: peg_downward's is psi)."""
    hint = (f"ZYX angles are singular where the middle angle of rotate_zyx ('{out}' here) is "
            f"+-90 deg; keep '{out}' in position control away from it, or turn the chain's "
            "frames so the motion uses the first or the third angle")
    return Diagnostic(message, pos, key_path=key_path, severity="warning", hint=hint)


def theta_diagnostics(task: Task) -> list[Diagnostic]:
    """A warning where a ZYX ``theta`` output can reach +-90 deg (module docstring)."""
    found: list[Diagnostic] = []
    thetas = {t.coords[1] for ch in task.chains.values() for t in ch.transforms()
              if isinstance(t, RotateZYX) and not t.uncertain}
    watched = {name for name, out in task.outputs.items()
               if isinstance(out.expr, Name) and out.expr.id in thetas}
    # Where theta can start: the largest absolute setpoint any state gives it.
    start = max((abs(c.setpoint_si) for st in task.states.values()
                 for o, c in st.constraints.items()
                 if o in watched and isinstance(c, PositionMode) and not c.relative),
                default=0.0)
    for sname, state in task.states.items():
        for out in sorted(watched & set(state.constraints)):
            c = state.constraints[out]
            path = f"states.{sname}.constraints.{out}"
            if isinstance(c, VelocityMode) and state.timeout is not None:
                # A timed velocity move is bounded: |v| * timeout from where theta starts.
                reach = start + abs(c.velocity_si) * state.timeout.after_s
                if reach >= math.pi / 2 - THETA_MARGIN_RAD:
                    found.append(_warning(
                        f"'{out}' moves at {format_quantity(c.velocity_si, ANGULAR_VELOCITY)} "
                        f"for up to {format_quantity(state.timeout.after_s, TIME)} in state "
                        f"'{sname}' and can come within 15 deg of 90 deg, where the ZYX "
                        "angles are singular", path, c.pos, out))
            elif isinstance(c, VelocityMode | ForceMode | CompliantMode):
                found.append(_warning(
                    f"'{out}' is under {c.mode} control in state '{sname}' and can reach "
                    "+-90 deg, where the ZYX angles are singular", path, c.pos, out))
            elif isinstance(c, PositionMode) and not c.relative and \
                    abs(abs(c.setpoint_si) - math.pi / 2) < THETA_MARGIN_RAD:
                found.append(_warning(
                    f"the setpoint of '{out}' in state '{sname}' is "
                    f"{format_quantity(c.setpoint_si, ANGLE)}, within 15 deg of 90 deg, "
                    "where the ZYX angles are singular", path, c.pos, out))
    return found
