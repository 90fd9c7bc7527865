"""The state regions of sim.peg_regions: every state's own recipe pose (sim.peg_poses,
recognised from MuJoCo's contacts in tests/sim/test_peg_contacts.py) lies in its region
wherever the part is within its bounds, and a measured pose no part pose within them can
explain rules a state out."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from sim import PegSceneParams
from sim.peg_poses import Pose, PosingModel, state_poses
from sim.peg_regions import PartPoses, floor_tilt_max_rad, part_grid, possible, regions
from sim.peg_truth import shape_of

PARAMS = PegSceneParams(depth_m=0.006)  # the shipped task's slot
SHAPE = shape_of(PARAMS)
BOUNDS = ((-0.002, 0.002), (-0.0005, 0.0005), (math.radians(-1.0), math.radians(1.0)))
GRID = part_grid(*BOUNDS)  # the shipped task's declared part uncertainty
R = SHAPE.peg_radius_m


def _one(dy: float, dz: float, dtheta: float) -> PartPoses:
    return PartPoses(np.array([dy]), np.array([dz]), np.array([dtheta]))


def _measured(pose: Pose, dy: float, dz: float, dtheta: float) -> tuple[float, float, float]:
    """The pose in the nominal frame of a part offset by (dy, dz) and turned by dtheta."""
    c, s = math.cos(dtheta), math.sin(dtheta)
    return (dy + c * pose.y_m - s * pose.z_m, dz + s * pose.y_m + c * pose.z_m,
            pose.theta_rad + dtheta)


@pytest.fixture(scope="module")
def poses() -> dict[str, Pose]:
    return state_poses(PosingModel(PARAMS))


def test_every_state_is_possible_at_its_own_pose_wherever_the_part_is(
        poses: dict[str, Pose]) -> None:
    """Each of S0..S22, at its recipe pose, with the part at every corner of its bounds."""
    boxes = regions(SHAPE)
    assert set(poses) <= set(boxes)
    corners = itertools.product(*BOUNDS)
    for (dy, dz, dth), (sid, pose) in itertools.product(list(corners), poses.items()):
        y, z, theta = _measured(pose, dy, dz, dth)
        assert possible(boxes[sid], y, z, theta, _one(dy, dz, dth), R).all(), (sid, dy, dz)


def test_the_side_is_known_past_the_parts_offset_bound(poses: dict[str, Pose]) -> None:
    """A corner on the top left of the slot is left of the slot's centre by at least
    ``w + c - r`` (0.7 mm): measured 1.5 mm right of the nominal hole, more than the part's
    2 mm offset can explain, it is impossible, and its mirror is not; near the nominal hole
    both are possible (the ambiguity the part's uncertainty leaves)."""
    boxes = regions(SHAPE)
    top = poses["S1"].z_m
    assert not possible(boxes["S1"], 0.0015, top, 0.0, GRID, R).any()
    assert possible(boxes["S2"], 0.0015, top, 0.0, GRID, R).any()
    assert not possible(boxes["S2"], -0.0015, top, 0.0, GRID, R).any()
    assert possible(boxes["S1"], 0.0, top, 0.0, GRID, R).any()
    assert possible(boxes["S2"], 0.0, top, 0.0, GRID, R).any()
    # the part poses that allow it: offset at least 0.7 mm - margin to the right
    assert GRID.y_m[possible(boxes["S1"], 0.0, top, 0.0, GRID, R)].min() >= 0.0005


def test_the_floor_is_only_where_the_slots_depth_and_the_parts_height_allow(
        poses: dict[str, Pose]) -> None:
    """The goal needs the peg's bottom at the floor's height, -6 mm +- 0.5 mm: on the top
    surface (z = 0) or 1 mm above the lowest floor it is out; a peg in the slot 3 mm down
    can be in no top or rim state."""
    boxes = regions(SHAPE)
    assert possible(boxes["S18"], 0.0, -0.0062, 0.0, GRID, R).any()
    for z in (0.0, -0.0045, -0.0075):
        assert not possible(boxes["S18"], 0.0, z, 0.0, GRID, R).any(), z
    for sid in ("S1", "S2", "S3", "S4", "S5", "S6", "S7", "S8"):
        assert not possible(boxes[sid], 0.0, -0.003, 0.0, GRID, R).any(), sid
    assert possible(boxes["S9"], 0.0, -0.003, 0.0, GRID, R).any()
    # on the floor 6.2 mm down: the part is 0.2 mm low, give or take the margin and the
    # lowest corner's drop with the part's tilt (0.09 mm at 1 deg)
    lows = GRID.z_m[possible(boxes["S18"], 0.0, -0.0062, 0.0, GRID, R)]
    assert -0.00036 < lows.min() <= -0.0002 <= lows.max() < -0.00004


def test_a_peg_on_the_floor_is_tilted_at_most_what_the_walls_allow() -> None:
    """On the floor the peg's lower corner is against one wall and its side at most
    against the other wall's top edge: d cos(t) + (h - c) tan(t) = 2 w at the bound
    (4.48 deg here). A peg whose bottom centre is where an inserted one's would be but
    tilted 5 deg relative to the part (a wedged S14 of a tree run: 5.1 deg, 0.9 mm up)
    is not in; at 4 deg it is; the part's own turn counts (theta - part theta)."""
    t = floor_tilt_max_rad(SHAPE)
    w, c, h = SHAPE.half_width_m, SHAPE.chamfer_m, SHAPE.depth_m
    assert 2 * R * math.cos(t) + (h - c) * math.tan(t) == pytest.approx(2 * w, abs=1e-12)
    assert math.degrees(t) == pytest.approx(4.48, abs=0.01)
    boxes = regions(SHAPE)
    for tilt_deg, inside in ((4.0, True), (5.0, False), (-5.0, False)):
        tilt = math.radians(tilt_deg)
        z = -h + R * math.sin(abs(tilt))  # the lowest corner on the floor
        assert bool(possible(boxes["S18"], 0.0, z, tilt, _one(0.0, 0.0, 0.0), R)[0]) is inside
    # 5 deg measured with the part turned 1 deg the same way: 4 deg relative, in
    tilt = math.radians(5.0)
    part = _one(0.0, 0.0, math.radians(1.0))
    y, z, _ = _measured(Pose(0.0, -h + R * math.sin(math.radians(4.0)), 0.0), 0.0, 0.0,
                        math.radians(1.0))
    assert possible(boxes["S18"], y, z, tilt, part, R)[0]
