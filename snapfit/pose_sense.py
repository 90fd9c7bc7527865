"""What the robot's own kinematics say about a peg-in-hole tree's contact state.

The arm measures its flange, so the peg's pose (the outputs ``y``, ``z``, ``theta``, in
the NOMINAL hole frame) is known; the part's pose is known only within the task's declared
uncertainty. :mod:`sim.peg_regions` gives the region of the peg's bottom centre each
contact state allows; with the declared part bounds that is the support of the measured
pose's likelihood under each state. The router (``runtime.tree``) asks this module, after
every element, on the element's last sample:

- :meth:`PegPoseSense.possible`: may the peg be in this state, given where it is measured?
  The belief's mass on the states it rules out goes (a likelihood of zero), which tells a
  slide that ended left of the slot from one that ended right of it once the peg is
  measured farther from the nominal hole than the part can be offset;
- :meth:`PegPoseSense.goal`: the sensed goal test: the floor is where the peg's bottom is
  (the goal state is possible) and it presses on it (``Fz`` at least
  :data:`GOAL_PRESS_N`). Never the simulator's truth.

Built only for the ``peg_in_hole`` scene with uniform (or fixed) part uncertainties;
otherwise :func:`pose_sense` gives None and the router runs as before
(docs/peg_tree.md, "Kinematic sensing").
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from dsl.model import Distribution, Task
from sim.peg_contacts import GOAL, UNLISTED, HoleShape
from sim.peg_regions import PartBounds, Region, possible, regions
from snapfit.episode import peg_params_of

GOAL_PRESS_N = 5.0
"""The least force along z [N] (pressing down) at an element's end for the goal to be
sensed: Downward presses up to its 10 N stop, so a peg on the floor reads 10 N there; the
slides and turns press with 2 N only, and a peg hovering in the slot reads about 0. Below
it the goal is not confirmed (a success leaf re-plans; the next Downward presses)."""


def _bounds(d: Distribution | None) -> tuple[float, float] | None:
    if d is None:
        return (0.0, 0.0)
    if d.kind == "uniform":
        return (d.params_si[0], d.params_si[1])
    if d.kind == "fixed":
        return (d.params_si[0], d.params_si[0])
    return None  # unbounded: nothing is ruled out


@dataclass(frozen=True)
class PegPoseSense:
    """The peg scene's state regions and its declared part bounds (module docstring)."""

    shape: HoleShape
    part: PartBounds
    regions: Mapping[str, Region]

    def _tilt_m(self, end: Mapping[str, float]) -> float:
        tilt = abs(end.get("theta", 0.0)) + self.part.max_tilt_rad
        return self.shape.peg_radius_m * math.sin(min(tilt, math.pi / 2))

    def possible(self, state: str, end: Mapping[str, float]) -> bool:
        """Whether the peg, measured at ``end`` (channel -> its last value, SI), may be in
        ``state``. A contact set the table does not list (``unlisted``), or an end without
        the pose, rules nothing out; a state the geometry does not know is none the peg can
        be in (``aborted``: the trials' safety stop, and this element was not stopped)."""
        region = self.regions.get(state)
        if region is None:
            return state == UNLISTED.id
        if "y" not in end or "z" not in end:
            return True
        return possible(region, end["y"], end["z"], self._tilt_m(end), self.part)

    def goal(self, end: Mapping[str, float]) -> bool | None:
        """The goal is sensed: the bottom at the floor's height and pressing on it (None
        without the pose or the force)."""
        if "z" not in end or "Fz" not in end:
            return None
        return self.possible(GOAL, end) and end["Fz"] >= GOAL_PRESS_N


def pose_sense(task: Task) -> PegPoseSense | None:
    """The kinematic sense of ``task`` (None for another scene or an unbounded part)."""
    if task.scene.name != "peg_in_hole":
        return None
    u = task.scene.uncertainties
    y, z, theta = (_bounds(u.get(k)) for k in ("part_y", "part_z", "part_theta"))
    if y is None or z is None or theta is None:
        return None
    p = peg_params_of(task)
    shape = HoleShape(half_width_m=p.slot_width_m / 2, chamfer_m=p.chamfer_m,
                      depth_m=p.depth_m, peg_radius_m=p.peg_diameter_m / 2)
    return PegPoseSense(shape, PartBounds(y, z, theta), regions(shape))


__all__ = ["GOAL_PRESS_N", "PegPoseSense", "pose_sense"]
