"""runtime.tree_cycles: a run is going round when the same elements and labels brought
the peg back to the same measured pose, and the element about to run is the one that ran
next then (the Left/Right loops of the peg tree, seed 70: Left ends at y = -1.96 mm
every time, Right at 1.24 to 1.52 mm)."""

from __future__ import annotations

import math
from typing import Any

from runtime.tree_cycles import CYCLE_POSE_M, CYCLE_TILT_RAD, cycling, same_end


def _rec(element: str, label: str, y_mm: float, z_mm: float = 0.0,
         theta_deg: float = 0.0) -> dict[str, Any]:
    return {"element": element, "label": label,
            "end": {"y": y_mm * 1e-3, "z": z_mm * 1e-3, "theta": math.radians(theta_deg),
                    "Fz": 2.0}}


def test_left_and_right_alternating_back_to_the_same_place_is_a_cycle() -> None:
    runs = [_rec("Downward", "c2", 0.0), _rec("Left", "c9", -1.98), _rec("Right", "c5", 1.40),
            _rec("Left", "c9", -1.96)]
    assert cycling(runs, "Right")          # Right would carry the peg back over the slot
    assert not cycling(runs, "Downward")   # not what ran next then
    assert not cycling(runs[:3], "Left")   # once round is not yet a cycle seen


def test_an_element_that_left_the_peg_where_it_was_is_a_cycle_of_one() -> None:
    runs = [_rec("Downward", "c1", -1.07, -0.14), _rec("Downward", "c1", -1.07, -0.14)]
    assert cycling(runs, "Downward") and not cycling(runs, "CW")


def test_another_label_or_pose_or_tilt_is_progress() -> None:
    base = [_rec("Left", "c9", -1.98), _rec("Right", "c5", 1.40)]
    assert not cycling([*base, _rec("Left", "c8", -1.98)], "Right")  # another label
    far = -1.98 - 1e3 * CYCLE_POSE_M - 0.01
    assert not cycling([*base, _rec("Left", "c9", far)], "Right")  # farther than the bound
    turned = math.degrees(CYCLE_TILT_RAD) + 0.01
    assert not cycling([*base, _rec("Left", "c9", -1.98, theta_deg=turned)], "Right")
    assert cycling([*base, _rec("Left", "c9", -1.98 + 0.4)], "Right")  # within 0.5 mm


def test_records_without_a_pose_never_cycle() -> None:
    a = {"element": "Left", "label": "c9", "end": {"Fz": 2.0}}
    assert not same_end(a, dict(a)) and not cycling([a, dict(a)], "Left")
