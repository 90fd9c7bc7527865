"""dsl.units: quantity text -> SI value and dimension, and back."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from dsl import units as u
from dsl.units import UnitError, parse_quantity

# Each dimension with the spellings of it the task language reads: (text, SI value).
SPELLINGS: dict[u.Dims, list[tuple[str, float]]] = {
    u.LENGTH: [("-3 mm", -0.003), ("2.5 cm", 0.025), ("1 m", 1.0)],
    u.ANGLE: [("180 deg", math.pi), ("0.5 rad", 0.5)],
    u.FORCE: [("4 N", 4.0)],
    u.TORQUE: [("5 N m", 5.0), ("5 N*m", 5.0), ("300 N mm", 0.3)],
    u.VELOCITY: [("40 mm/s", 0.04), ("0.1 m/s", 0.1)],
    u.ANGULAR_VELOCITY: [("60 deg/s", math.pi / 3), ("2 rad/s", 2.0)],
    u.TIME: [("3 s", 3.0), ("20 ms", 0.02)],
    u.RATE: [("8 /s", 8.0), ("8 1/s", 8.0)],
    u.FORCE_GAIN: [("0.5 mm/s/N", 0.0005)],
    u.TORQUE_GAIN: [("20 deg/s/(N m)", 20 * math.pi / 180)],
    u.STIFFNESS: [("1 N/mm", 1000.0)],
    u.ANGULAR_STIFFNESS: [("2 N m/rad", 2.0)],
    (2, 0, 0, 0): [("2 m^2", 2.0)],
    u.DIMENSIONLESS: [("7", 7.0)],
}


@pytest.mark.parametrize(("text", "value_si", "dims"), [
    (text, value_si, dims) for dims, forms in SPELLINGS.items() for text, value_si in forms])
def test_parse_quantity_gives_si_value_and_dims(text: str, value_si: float, dims: u.Dims) -> None:
    """Every unit form of the task language reads to the right SI value and dimension."""
    q = u.parse_quantity(text)
    assert q.value_si == pytest.approx(value_si, rel=1e-12)
    assert q.dims == dims


def test_quotients_are_left_associative_and_products_bind_like_reading() -> None:
    """``mm/s/N`` is (mm/s)/N and ``N m/rad`` is (N m)/rad, as units are read aloud."""
    assert u.parse_unit("mm/s/N")[1] == u.div(u.VELOCITY, u.FORCE)
    assert u.parse_unit("N m/rad")[1] == u.div(u.TORQUE, u.ANGLE)


def test_unit_text_keeps_the_written_form_with_blanks_collapsed() -> None:
    """The unit as written survives (for to_text), normalised only in its blanks."""
    q = u.parse_quantity("20 deg/s/(N  m)")
    assert (q.unit_text, q.written) == ("deg/s/(N m)", 20.0)


def test_unknown_unit_suggests_the_closest_and_lists_the_valid_ones() -> None:
    """An unknown unit names itself, a suggestion, and the units there are."""
    with pytest.raises(u.UnitError) as e:
        u.parse_quantity("3 mmm")
    assert e.value.message == (
        "unknown unit 'mmm' (did you mean 'mm'?); units are m, cm, mm, um, kg, g, s, ms, "
        "rad, deg, N, mN, kN, Nm, Nmm, Hz")
    assert e.value.offset == 2


@pytest.mark.parametrize("text", ["mm", "3 (mm", "3 mm)", "3 mm/", "3 mm %"])
def test_malformed_quantities_raise_unit_error(text: str) -> None:
    """Malformed quantity text is a UnitError, never another exception."""
    with pytest.raises(u.UnitError):
        u.parse_quantity(text)


@pytest.mark.parametrize(
    ("value_si", "dims", "text"),
    [
        (0.025, u.LENGTH, "25 mm"),
        (math.radians(10), u.ANGLE, "10 deg"),
        (4.0, u.FORCE, "4 N"),
        (1.0, u.TORQUE, "1 N m"),
        (-0.04, u.VELOCITY, "-40 mm/s"),
        (math.radians(60), u.ANGULAR_VELOCITY, "60 deg/s"),
        (3.0, u.TIME, "3 s"),
        (0.001, u.TIME, "1 ms"),
        (8.0, u.RATE, "8 /s"),
        (0.0005, u.FORCE_GAIN, "0.5 mm/s/N"),
        (2.5, u.DIMENSIONLESS, "2.5"),
        (2.0, (2, 0, 0, 0), "2 m^2"),
        (100 / math.radians(1), u.ANGULAR_STIFFNESS, "100 N m/deg"),
        (1.0, u.ANGULAR_STIFFNESS, "1 N m/rad"),
        (0.1, u.ANGLE, "0.1 rad"),
    ],
)
def test_format_quantity_picks_a_readable_unit(value_si: float, dims: u.Dims, text: str) -> None:
    """Lengths show in mm, angles in deg, short times in ms; trailing zeros are trimmed; a
    value the readable unit gives only with a long tail (1 N m/rad is 0.01745329... N m/deg)
    is shown in the SI unit."""
    assert u.format_quantity(value_si, dims) == text


@given(
    st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False),
    st.sampled_from([u.LENGTH, u.ANGLE, u.FORCE, u.TORQUE, u.VELOCITY, u.ANGULAR_VELOCITY,
                     u.TIME, u.RATE, u.FORCE_GAIN, u.TORQUE_GAIN, u.STIFFNESS, u.ANGULAR_STIFFNESS,
                     u.DIMENSIONLESS, (0, 0, 2, 1)]),
)
def test_format_quantity_round_trips_exactly(value_si: float, dims: u.Dims) -> None:
    """parse_quantity(format_quantity(v, d)) gives back exactly v and d."""
    q = u.parse_quantity(u.format_quantity(value_si, dims))
    assert (q.value_si, q.dims) == (value_si, dims)


def test_dims_words_name_the_dimension_and_its_unit() -> None:
    """Messages name dimensions in words with a unit: 'a force [N]'."""
    assert u.dims_words(u.FORCE) == "a force [N]"
    assert u.dims_words(u.LENGTH) == "a length [mm]"
    assert u.dims_words(u.DIMENSIONLESS) == "a plain number"


@pytest.mark.parametrize(("text", "says"), [
    ("-12 mm/min", "unknown unit 'min' (times are in s or ms: 1 min is 60 s)"),
    ("3 sec", "unknown unit 'sec' (times are in s or ms: write 's')"),
])
def test_a_time_unit_the_files_do_not_take_says_which_they_do(text: str, says: str) -> None:
    """'mm/min' suggested 'm' (a length, by spelling): the clock's units instead."""
    with pytest.raises(UnitError) as e:
        parse_quantity(text)
    assert str(e.value).startswith(says)
