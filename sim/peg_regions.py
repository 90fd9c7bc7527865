"""Where each contact state can leave the peg, from the geometry alone (no MuJoCo).

The robot measures its flange, so the peg's pose (the chain's outputs ``y``, ``z``,
``theta``: its bottom centre and tilt in the NOMINAL hole frame) exactly; what it does
not know is the part's pose, only that it lies within the task's declared uncertainty
(``part_y``, ``part_z``, ``part_theta``). A contact state of :mod:`sim.peg_contacts` puts
the peg's bottom centre, in the TRUE hole frame, in a region fixed by the slot's shape: a
corner on the top surface left of the opening is at least ``w + c`` left of the centre,
a peg inside the slot is within ``w - r`` of it, on the floor at ``-h``, and so on. A
measured pose that a candidate part pose cannot bring into a state's region rules out
that pair of state and part pose: this is the support of the measurement's likelihood
(flat on it, zero off it; nothing is assumed about where inside its region a state leaves
the peg). ``snapfit.pose_sense`` keeps the tree's belief over pairs of contact state and
candidate part pose with it, and senses the goal (docs/peg_tree.md, "Kinematic sensing").

A state is what :func:`sim.peg_contacts.classify` names it, so a region's bounds along
the surfaces follow the recogniser's reach (``TOL_M``, 0.2 mm: a corner is a contact within
it of the peg's side, the rim reaches it onto the top and down the wall), and its bounds
across them are physical (the peg does not go into the part). Each region is a box in
(y, z) of the bottom centre [m] in the part's frame (inside the slot, two: its funnel),
made wider by :data:`MARGIN_M` and by what a tilt moves the corners (:func:`possible`).
Boxes are generous on purpose: a state wrongly ruled out costs the belief its truth, one
kept costs only the information.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim.peg_contacts import GOAL, STATES, TOL_M, HoleShape

MARGIN_M = 0.0001
"""Slack on every side of a region [m]: contact penetration (0.01-0.05 mm at 10 N, more
in a wedge: a peg wedged 11 deg over in the slot, S14, lay 0.07 mm past its box in a tree
run) and a rounding."""
FAR_M = 1.0
"""An unbounded side of a region [m]."""
GRID_Y_M = 0.0002
"""The candidate part poses' spacing along y [m] (:func:`part_grid`): about the margin."""
GRID_Z_M = 0.0001
"""... along z [m]: the top surface's height is measured to a tenth of a millimetre."""
GRID_THETA_N = 5
"""... and the number of candidate angles."""


@dataclass(frozen=True)
class PartPoses:
    """Candidate poses of the part (one per entry): its offset along y and z [m] and its
    rotation about x [rad], as arrays of one length."""

    y_m: np.ndarray
    z_m: np.ndarray
    theta_rad: np.ndarray

    def __len__(self) -> int:
        return len(self.y_m)


def part_grid(y_m: tuple[float, float], z_m: tuple[float, float],
              theta_rad: tuple[float, float]) -> PartPoses:
    """Every corner of a grid over the declared box of the part's pose: :data:`GRID_Y_M`,
    :data:`GRID_Z_M` apart, and :data:`GRID_THETA_N` angles (a fixed pose is one value)."""
    def axis(lo: float, hi: float, n: int) -> np.ndarray:
        return np.linspace(lo, hi, max(n, 1)) if hi > lo else np.array([lo])
    ys = axis(*y_m, math.ceil((y_m[1] - y_m[0]) / GRID_Y_M) + 1)
    zs = axis(*z_m, math.ceil((z_m[1] - z_m[0]) / GRID_Z_M) + 1)
    ts = axis(*theta_rad, GRID_THETA_N)
    gy, gz, gt = np.meshgrid(ys, zs, ts, indexing="ij")
    return PartPoses(gy.ravel(), gz.ravel(), gt.ravel())


@dataclass(frozen=True)
class Region:
    """Bounds of the peg's bottom centre in the true hole frame [m], before the slack."""

    y_lo: float
    y_hi: float
    z_lo: float
    z_hi: float
    tilt_max_rad: float = math.pi / 2
    """The most the peg can be tilted relative to the part there [rad] (no bound: pi/2)."""


def floor_tilt_max_rad(shape: HoleShape) -> float:
    """The most a peg whose bottom is on the slot's floor can be tilted [rad]: its lower
    corner on the floor against one wall, its side against the other wall's top edge (the
    chamfer's foot, ``h - c`` above the floor), so ``d cos(t) + (h - c) tan(t) = 2 w``
    (``d`` the peg's diameter, ``w`` the slot's half width; no slack: a wedged peg tilted
    past it is not on the floor, and a false in costs more than a false out). The 10 mm
    peg in the 10.4 mm, 6 mm deep slot with 0.5 mm chamfers: 4.48 deg; the inserted pegs
    of 700 tree runs were at most 3.97 deg over, the wedged ones (S14) 4.6 to 7.1 deg.
    The root by bisection: scipy.optimize would give the same root (to 1e-16 rad) but
    takes 0.7 s to import, once per process of every peg run."""
    w, c, h, r = shape.half_width_m, shape.chamfer_m, shape.depth_m, shape.peg_radius_m
    d, wall = 2.0 * r, h - c
    lo, hi = 0.0, math.pi / 2  # d cos + wall tan rises from d (< 2 w) to infinity
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if d * math.cos(mid) + wall * math.tan(mid) > 2.0 * w:
            hi = mid
        else:
            lo = mid
    return lo


Boxes = tuple[Region, ...]
"""A state's region: the union of its boxes."""


def regions(shape: HoleShape) -> dict[str, Boxes]:
    """Each state's region (the module docstring), by state id; S0 and every state the
    table lists. Inside the slot the region is its funnel: between the walls below the
    chamfers' foot, up to ``c`` wider a side within the chamfers' height."""
    w, c, h, r = shape.half_width_m, shape.chamfer_m, shape.depth_m, shape.peg_radius_m
    t = TOL_M                              # the recogniser's reach of a feature
    top = (0.0, 0.0)                       # a corner or the bottom on the top surface
    rim = (-c - 2 * t, 0.0)                # a corner on the rim: down to t below its foot
    inside = w - r                         # the peg between the walls
    # a corner on the top: the top is named beyond t of the rim, the corner within t of
    # the peg's side, so the centre is left of this
    left_of = -(w + c) + r - t
    out: dict[str, Boxes] = {k: (v,) for k, v in {
        "S0": Region(-FAR_M, FAR_M, 0.0, FAR_M),
        "S1": Region(-FAR_M, left_of, *top), "S2": Region(-left_of, FAR_M, *top),
        # the bottom face on a rim rests on its top edge (a flat face on a 45 deg slope
        # touches its higher edge): at the top's height, give or take the tilt
        "S3": Region(-(w + c) - r, -w + r, *top), "S4": Region(w - r, w + c + r, *top),
        "S5": Region(-FAR_M, left_of, *top), "S6": Region(-left_of, FAR_M, *top),
        # a corner on the rim: the rim is named from t inside the wall to t onto the top
        "S7": Region(-(w + c) + r - 2 * t, -w + r + t, *rim),
        "S8": Region(w - r - t, w + c - r + 2 * t, *rim),
        GOAL: Region(-inside, inside, -h, -h, floor_tilt_max_rad(shape)),
        "S19": Region(-FAR_M, -(w + c) - r, *top), "S20": Region(w + c + r, FAR_M, *top),
        "S21": Region(-FAR_M, -(w + c) - r, *top), "S22": Region(w + c + r, FAR_M, *top),
    }.items()}

    def funnel(z_hi: float) -> Boxes:
        walls = Region(-inside, inside, -h, min(z_hi, -c))
        if z_hi <= -c:
            return (walls,)
        entry = w + c - r                  # the chamfers widen the opening by c a side
        return (walls, Region(-entry, entry, -c, z_hi))

    for i in (10, 11, 14, 15, 16, 17):     # a corner on a wall: the bottom below the rim
        out[f"S{i}"] = funnel(-c)
    for i in (12, 13):                     # a side on a rim: the bottom below the touch
        out[f"S{i}"] = funnel(-TOL_M)
    for s in STATES:  # the rest (S9) in the slot: between the walls, above the floor
        out.setdefault(s.id, funnel(0.0))
    return out


def possible(boxes: Boxes, y_m: float, z_m: float, theta_rad: float,
             parts: PartPoses, radius_m: float) -> np.ndarray:
    """For each candidate part pose, whether it puts the measured bottom centre ``(y_m,
    z_m)`` (nominal hole frame) and tilt ``theta_rad`` in one of ``boxes``: the pose taken into
    that part's frame, and the region widened by :data:`MARGIN_M` and by what the tilt
    relative to that part (``theta - part theta``) moves the peg's corners: its
    lowest point below the centre (``r sin``, ``radius_m`` the peg's radius), its corners in
    toward the centre (``r (1 - cos)``); and the tilt relative to the part (``theta -
    part theta``) within the box's bound (the floor's, :func:`floor_tilt_max_rad`)."""
    dy, dz = y_m - parts.y_m, z_m - parts.z_m
    c, s = np.cos(parts.theta_rad), np.sin(parts.theta_rad)
    y_rel, z_rel = c * dy + s * dz, -s * dy + c * dz
    relative_tilt = np.abs(theta_rad - parts.theta_rad)
    tilt = np.minimum(relative_tilt, math.pi / 2)
    slack_z = MARGIN_M + radius_m * np.sin(tilt)
    slack_y = MARGIN_M + radius_m * (1.0 - np.cos(tilt))  # a tilted peg's corners come in
    out = np.zeros(len(parts), dtype=bool)
    for b in boxes:
        out |= ((b.y_lo - slack_y <= y_rel) & (y_rel <= b.y_hi + slack_y)
                & (b.z_lo - slack_z <= z_rel) & (z_rel <= b.z_hi + slack_z)
                & (relative_tilt <= b.tilt_max_rad))
    return out


__all__ = [
    "FAR_M",
    "GRID_THETA_N",
    "GRID_Y_M",
    "GRID_Z_M",
    "MARGIN_M",
    "Boxes",
    "PartPoses",
    "Region",
    "floor_tilt_max_rad",
    "part_grid",
    "possible",
    "regions",
]
