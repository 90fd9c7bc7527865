"""The transient-contact model both the impact caps (runtime.impact) and the approach
learner (learn.approach) use: F = |v| sqrt(m k), and its inverses for v and k."""

from __future__ import annotations

import math

import pytest

from dsl.transient_contact import capped_speed_m_s, impact_force_n, stiffness_from_impact


def test_the_impact_of_4_kg_on_a_1e6_n_per_m_contact_at_20_mm_s_is_40_n() -> None:
    """sqrt(4 kg * 1e6 N/m) = 2000 N s/m; either direction of motion."""
    assert impact_force_n(0.02, 4.0, 1e6) == pytest.approx(40.0)
    assert impact_force_n(-0.02, 4.0, 1e6) == pytest.approx(40.0)


def test_the_capped_speed_and_the_stiffness_invert_the_impact() -> None:
    v = capped_speed_m_s(60.0, 4.0, 1e6)
    assert v == pytest.approx(0.030)
    assert impact_force_n(v, 4.0, 1e6) == pytest.approx(60.0)
    assert stiffness_from_impact(40.0, -0.02, 4.0) == pytest.approx(1e6)


def test_a_contact_of_no_stiffness_caps_no_speed() -> None:
    assert capped_speed_m_s(60.0, 4.0, 0.0) == math.inf
