"""The result's stored values are shown to 4 significant digits in their readable unit."""

from __future__ import annotations

import math

from dsl import units as u
from snapfit.report import _stored


def test_a_stored_length_is_rounded_in_mm_not_in_m() -> None:
    """Rounded in SI first, 1.076 mm came out as 1.0759999999999998 mm."""
    assert _stored(0.001076, u.LENGTH) == "1.076 mm"
    assert _stored(12.34567, u.FORCE) == "12.35 N"
    assert _stored(math.radians(30.0), u.ANGLE) == "30 deg"
    assert _stored(float("nan"), u.LENGTH) == "never kept"
    assert _stored(2.5, None) == "2.5"
