"""sample_uncertainties: reproducible per seed, independent of mapping order, in range."""

from __future__ import annotations

import pytest

from sim import SimError, sample_uncertainties

SPECS = {
    "box_dx_m": ("uniform", (-0.003, 0.003)),
    "z_u_m": ("normal", (0.0, 0.001)),
    "friction": ("fixed", (0.3,)),
    "box_yaw_rad": ("uniform", (-0.035, 0.035)),
}


def test_same_seed_same_values_whatever_the_order() -> None:
    a = sample_uncertainties(SPECS, seed=11)
    b = sample_uncertainties(dict(reversed(list(SPECS.items()))), seed=11)
    assert a == b
    assert a != sample_uncertainties(SPECS, seed=12)


def test_values_lie_in_their_ranges() -> None:
    for seed in range(200):
        v = sample_uncertainties(SPECS, seed)
        assert -0.003 <= v["box_dx_m"] <= 0.003
        assert -0.035 <= v["box_yaw_rad"] <= 0.035
        assert v["friction"] == 0.3
        assert abs(v["z_u_m"]) < 0.006


def test_normal_has_the_declared_spread() -> None:
    values = [sample_uncertainties({"x": ("normal", (1.0, 0.5))}, s)["x"] for s in range(2000)]
    mean = sum(values) / len(values)
    std = (sum((x - mean) ** 2 for x in values) / len(values)) ** 0.5
    assert mean == pytest.approx(1.0, abs=0.05)
    assert std == pytest.approx(0.5, rel=0.08)


def test_bad_specs_name_the_uncertainty_and_the_choices() -> None:
    with pytest.raises(
        SimError,
        match="uncertainty 'x': unknown distribution 'beta'; "
        "distributions are fixed, normal, uniform",
    ):
        sample_uncertainties({"x": ("beta", (1.0, 2.0))}, 0)
    with pytest.raises(SimError, match="uniform takes 2 parameter"):
        sample_uncertainties({"x": ("uniform", (1.0,))}, 0)
