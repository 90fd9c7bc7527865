"""Where each contact state can leave the peg, from the geometry alone (no MuJoCo).

The robot measures its flange, so the peg's pose (the chain's outputs ``y``, ``z``,
``theta``: its bottom centre and tilt in the NOMINAL hole frame) exactly; what it does
not know is the part's pose, only that it lies within the task's declared uncertainty
(``part_y``, ``part_z``, ``part_theta``). A contact state of :mod:`sim.peg_contacts` puts
the peg's bottom centre, in the TRUE hole frame, in a region fixed by the slot's shape: a
corner on the top surface left of the opening is at least ``w + c`` left of the centre,
a peg inside the slot is within ``w - r`` of it, on the floor at ``-h``, and so on. A
measured pose that no part pose within its bounds can bring into a state's region rules
the state out: this is the support of the measurement's likelihood under that state
(flat on it, zero off it; nothing is assumed about where inside its region a state leaves
the peg). ``snapfit.pose_sense`` uses it to weigh the tree's belief and to sense the goal
(docs/peg_tree.md, "Kinematic sensing").

Each region is a box in (y, z) of the bottom centre [m], made wider by :data:`MARGIN_M`
and by what a tilt moves the lowest point (``r sin |tilt|``) or the part's rotation moves
a point at the box's far end. Boxes are generous on purpose: a state wrongly ruled out
costs the belief its truth, one kept costs only the information.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sim.peg_contacts import GOAL, STATES, TOL_M, HoleShape

MARGIN_M = 0.00015
"""Slack on every side of a region [m]: contact penetration (0.01-0.05 mm), the tilt's
small shift of a corner along y (``r (1 - cos)``, 0.04 mm at 5 deg), and a rounding."""
FAR_M = 1.0
"""An unbounded side of a region [m]."""


@dataclass(frozen=True)
class PartBounds:
    """The declared range of the part's pose: its offset along y and z [m] and its
    rotation about x [rad] (``lo``, ``hi`` each)."""

    y_m: tuple[float, float]
    z_m: tuple[float, float]
    theta_rad: tuple[float, float]

    @property
    def max_tilt_rad(self) -> float:
        return max(abs(self.theta_rad[0]), abs(self.theta_rad[1]))


@dataclass(frozen=True)
class Region:
    """Bounds of the peg's bottom centre in the true hole frame [m], before the slack."""

    y_lo: float
    y_hi: float
    z_lo: float
    z_hi: float


def regions(shape: HoleShape) -> dict[str, Region]:
    """Each state's region (the module docstring), by state id; S0 and every state the
    table lists."""
    w, c, h, r = shape.half_width_m, shape.chamfer_m, shape.depth_m, shape.peg_radius_m
    top = (0.0, 0.0)                       # a corner or the bottom on the top surface
    rim = (-c, 0.0)                        # on the chamfer: down to its foot
    inside_y = (-(w - r), w - r)           # the peg between the walls
    left_of = -(w + c) + r                 # a left corner on the top: the centre left of this
    out: dict[str, Region] = {
        "S0": Region(-FAR_M, FAR_M, 0.0, FAR_M),
        "S1": Region(-FAR_M, left_of, *top), "S2": Region(-left_of, FAR_M, *top),
        "S3": Region(-(w + c) - r, -w + r, *rim), "S4": Region(w - r, w + c + r, *rim),
        "S5": Region(-FAR_M, left_of, -c, 0.0), "S6": Region(-left_of, FAR_M, -c, 0.0),
        "S7": Region(-(w + c) + r, -w + r, *rim), "S8": Region(w - r, w + c - r, *rim),
        GOAL: Region(*inside_y, -h, -h),
        "S19": Region(-FAR_M, -(w + c) - r, *top), "S20": Region(w + c + r, FAR_M, *top),
        "S21": Region(-FAR_M, -(w + c) - r, *top), "S22": Region(w + c + r, FAR_M, *top),
    }
    entry = w + c - r                      # the chamfers widen the opening by c a side
    for i in (10, 11, 14, 15, 16, 17):     # a corner on a wall: the bottom below the rim
        out[f"S{i}"] = Region(-entry, entry, -h, -c)
    for i in (12, 13):                     # a side on a rim: the bottom below the touch
        out[f"S{i}"] = Region(-entry, entry, -h, -TOL_M)
    for s in STATES:  # the rest (S9) in the slot: between the walls, above the floor
        out.setdefault(s.id, Region(-entry, entry, -h, 0.0))
    return out


def possible(region: Region, y_m: float, z_m: float, tilt_m: float,
             part: PartBounds) -> bool:
    """Whether a part pose within ``part`` puts the measured bottom centre ``(y_m, z_m)``
    (nominal hole frame) in ``region``. ``tilt_m``: how far the peg's tilt can lower its
    lowest point below the centre (``r sin |tilt|``) [m]."""
    sin_p = math.sin(part.max_tilt_rad)
    # the part's rotation moves a point by its distance from the hole's axis: at most the
    # region's far side, or where the peg is measured plus the part's offset
    far_y = min(max(abs(region.y_lo), abs(region.y_hi)),
                abs(y_m) + max(abs(part.y_m[0]), abs(part.y_m[1])))
    far_z = max(abs(region.z_lo), abs(region.z_hi))
    slack_y = MARGIN_M + far_z * sin_p
    slack_z = MARGIN_M + tilt_m + far_y * sin_p
    y_ok = (region.y_lo + part.y_m[0] - slack_y <= y_m
            <= region.y_hi + part.y_m[1] + slack_y)
    z_ok = (region.z_lo + part.z_m[0] - slack_z <= z_m
            <= region.z_hi + part.z_m[1] + slack_z)
    return y_ok and z_ok


__all__ = ["FAR_M", "MARGIN_M", "PartBounds", "Region", "possible", "regions"]
