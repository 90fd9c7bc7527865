"""A tree run going round in a cycle, seen from its own records.

The model's contact state does not say where along the part the peg is, so a tree can
choose, from the same belief, the same elements again and again: Left and Right
alternating on the rim, the peg carried back over the slot each time and never dropping
in (13 of 500 peg-tree runs ended so at the element bound). The runtime sees it happen:
an element about to run that, the last time it ran, led through the same elements and
labels back to the same measured pose. :func:`cycling` says so; the router then re-plans
with that element avoided for the next choice (``runtime.tree``).

Same pose: the element's end within :data:`CYCLE_POSE_M` in ``y`` and ``z`` and
:data:`CYCLE_TILT_RAD` in ``theta`` (the chain's outputs, as the records keep them), with
the same element and label. Cycles of up to :data:`MAX_CYCLE` elements are looked for.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

CYCLE_POSE_M = 0.0005
"""Two ends this close in y and z [m] are the same place: a slide that ended on its step
or against the rim again ends within a few tenths of a millimetre of where it did."""
CYCLE_TILT_RAD = math.radians(0.5)
"""... and this close in tilt [rad] (half a turn element's 1 deg step)."""
MAX_CYCLE = 3
"""The longest cycle looked for, in elements."""


def same_end(a: Mapping[str, Any], b: Mapping[str, Any]) -> bool:
    """Whether two element records are the same element, label and end pose (False
    without a pose)."""
    if a.get("element") != b.get("element") or a.get("label") != b.get("label"):
        return False
    ea, eb = a.get("end") or {}, b.get("end") or {}
    if not all(k in ea and k in eb for k in ("y", "z", "theta")):
        return False
    return (abs(ea["y"] - eb["y"]) <= CYCLE_POSE_M and abs(ea["z"] - eb["z"]) <= CYCLE_POSE_M
            and abs(ea["theta"] - eb["theta"]) <= CYCLE_TILT_RAD)


def cycling(records: Sequence[Mapping[str, Any]], upcoming: str) -> bool:
    """Whether running ``upcoming`` next repeats a cycle: for some length ``L`` up to
    :data:`MAX_CYCLE`, the last record is the same as the one ``L`` before it (the peg is
    back where it was, by the same element and label) and ``upcoming`` is the element that
    ran next then."""
    for n in range(1, MAX_CYCLE + 1):
        if (len(records) > n and records[-n].get("element") == upcoming
                and same_end(records[-1], records[-1 - n])):
            return True
    return False


__all__ = ["CYCLE_POSE_M", "CYCLE_TILT_RAD", "MAX_CYCLE", "cycling", "same_end"]
