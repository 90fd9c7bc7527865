"""snapfit.pose_sense on the shipped peg task: the belief over (contact state, part pose)
narrows the part with each measured pose, so what one element measured rules out states
at the next; the goal test needs the press at the floor's height."""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from snapfit.pose_sense import GOAL_PRESS_N, PegPoseSense, pose_sense

PEG_TREE = Path(__file__).resolve().parents[2] / "tasks" / "peg_in_hole.task"


@pytest.fixture()
def sense() -> PegPoseSense:
    got = pose_sense(dsl.load(PEG_TREE))
    assert got is not None
    return got


def _end(y_mm: float, z_mm: float, fz_n: float = 2.0) -> dict[str, float]:
    return {"y": y_mm * 1e-3, "z": z_mm * 1e-3, "theta": 0.0, "Fz": fz_n}


def test_a_touch_of_the_top_fixes_the_parts_height_for_the_next_element(
        sense: PegPoseSense) -> None:
    """On the top surface 0.4 mm below the nominal (S1 or S2), a peg measured at the same
    height after the next element cannot be in the slot with a corner on a wall (S10: its
    bottom below the chamfer, 0.5 mm under the top); without that first touch it could
    (the part may be 0.5 mm high)."""
    first, kept = sense.update({"S0": 1.0}, {"S0": {"S1": 0.5, "S2": 0.5}}, _end(0.0, -0.4, 10))
    # the touch keeps the part heights near it, and both states
    assert first == pytest.approx({"S1": 0.5, "S2": 0.5}) and kept == pytest.approx(1.0)
    moves = {"S1": {"S10": 0.5, "S3": 0.5}, "S2": {"S10": 0.5, "S4": 0.5}}
    after, kept = sense.update(first, moves, _end(-2.0, -0.4), commit=False)
    assert "S10" not in after and after.get("S3", 0.0) > 0.5 and kept < 1.0
    sense.reset()
    fresh, _ = sense.update(first, moves, _end(-2.0, -0.4))
    assert fresh.get("S10", 0.0) > 0.0


def test_a_side_far_from_the_nominal_hole_rules_out_the_other(sense: PegPoseSense) -> None:
    """Right of the nominal hole by more than the part's 2 mm offset and the peg's reach
    (0.7 mm), a corner on the top is on the right of the slot."""
    after, kept = sense.update({"S0": 1.0}, {"S0": {"S1": 0.5, "S2": 0.5}}, _end(3.0, 0.0, 10))
    assert after == pytest.approx({"S2": 1.0}) and kept == pytest.approx(0.5)


def test_the_goal_is_a_press_at_the_floors_height(sense: PegPoseSense) -> None:
    """6 mm down (the slot's depth) and pressing: in; not pressing, or pressing on the top
    surface, or 1.5 mm above the floor: out. A pose every state rules out gives nothing."""
    def after(end: dict[str, float]) -> dict[str, float]:
        sense.reset()  # from the slot: on the floor or still above it
        return sense.update({"S9": 1.0}, {"S9": {"S18": 0.5, "S9": 0.5}}, end)[0]

    floor = _end(0.0, -6.0, GOAL_PRESS_N + 5)
    assert sense.goal(floor, after(floor)) is True
    light = _end(0.0, -6.0, GOAL_PRESS_N - 3)
    assert sense.goal(light, after(light)) is False
    for z_mm in (0.0, -4.5):
        high = _end(0.0, z_mm, 11)
        assert sense.goal(high, after(high)) is False, z_mm
    assert sense.goal({"Fz": 11.0}, {"S18": 1.0}) is None
    assert sense.update({"S0": 1.0}, {"S0": {"S1": 1.0}}, _end(0.0, -3.0)) == ({}, 0.0)
    assert sense.update({"S0": 1.0}, {"S0": {"aborted": 1.0}}, _end(0.0, 0.0)) == ({}, 0.0)


def test_a_restart_keeps_what_was_measured_of_the_part(sense: PegPoseSense) -> None:
    """The part does not move: a restart (no move explains the pose) from a belief whose
    part posterior a touch of the top fixed 0.4 mm high keeps that height. Measured 0.3
    mm below the nominal top, the peg is then 0.7 mm under the part's top: in the slot
    below its chamfer (S10), not on a rim at the top's height (S3); from the uniform
    prior (no ``held``) it could be either (the part may be 0.3 mm low). A held part
    under which no state fits the pose falls back on the uniform prior."""
    def touched() -> dict[str, float]:
        sense.reset()
        return sense.update({"S0": 1.0}, {"S0": {"S1": 0.5, "S2": 0.5}},
                            _end(0.0, 0.4, 10))[0]

    end = _end(-2.0, -0.3)
    assert sense.restart(["S3", "S10"], end, held=touched()) == pytest.approx({"S10": 1.0})
    touched()
    assert set(sense.restart(["S3", "S10"], end)) == {"S3", "S10"}
    assert sense.restart(["S3"], _end(-2.0, -0.4), held=touched()) == pytest.approx(
        {"S3": 1.0})


def test_a_label_that_puts_the_belief_on_the_goal_does_not_vouch_for_it(
        sense: PegPoseSense) -> None:
    """A Downward whose label moves the whole belief to the goal, pressing 10 N: 6 mm down
    and upright it is in; 5.15 mm down, 1.6 mm to +y and 5 deg over (a peg wedged 1 mm
    above the floor, seed 254 of the peg tree) only part poses the elements before never
    favoured put it on the floor (0.6 % of those that explain the pose at all, below
    GOAL_EVIDENCE), so it is not in, though the moved posterior holds only them."""
    import math

    from snapfit.pose_sense import GOAL_EVIDENCE

    def pressed(y_mm: float, z_mm: float, theta_deg: float) -> bool | None:
        sense.reset()
        end = {"y": y_mm * 1e-3, "z": z_mm * 1e-3, "theta": math.radians(theta_deg),
               "Fz": 10.0}
        after, _ = sense.update({"S9": 1.0}, {"S9": {"S18": 1.0}}, end)
        assert after == pytest.approx({"S18": 1.0})
        return sense.goal(end, after)

    assert GOAL_EVIDENCE == pytest.approx(0.05)
    assert pressed(0.0, -6.0, 0.0) is True
    assert pressed(1.6, -5.15, -5.02) is False
