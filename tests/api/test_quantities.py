"""Units as objects: SI values exactly as a task file's text gives them, and clear errors."""

from __future__ import annotations

import math

import pytest

from dsl.errors import TaskFileError
from dsl.units import (
    ANGULAR_VELOCITY,
    FORCE,
    FORCE_GAIN,
    LENGTH,
    RATE,
    TORQUE_GAIN,
    VELOCITY,
    parse_quantity,
)
from snapfit.api import DimensionError, N, Nm, Quantity, deg, deg_s, m, mm, mm_s, ms, s

HERE = __file__


@pytest.mark.parametrize(("built", "text"), [
    (5 * mm, "5 mm"),
    (-40 * mm_s, "-40 mm/s"),
    (20 * N, "20 N"),
    (0.5 * mm_s / N, "0.5 mm/s/N"),
    (20 * deg_s / Nm, "20 deg/s/(N m)"),
    (8 / s, "8 /s"),
    (60 * deg_s, "60 deg/s"),
    (0.2 * deg, "0.2 deg"),
    (20 * ms, "20 ms"),
    (0.002 * Nm, "0.002 N m"),
])
def test_quantity_equals_the_task_file_text(built: Quantity, text: str) -> None:
    """number * unit has the SI value, dimension and unit text of the same task-file text."""
    q = parse_quantity(text)
    assert built.value_si == q.value_si
    assert built.dims == q.dims
    assert built.unit_text == q.unit_text
    assert str(built) == text


def test_dimensions_of_derived_units() -> None:
    """Products and quotients of units carry the dsl.units dimension tuples."""
    assert (5 * mm).dims == LENGTH
    assert (-40 * mm_s).dims == VELOCITY
    assert (20 * N).dims == FORCE
    assert (0.5 * mm_s / N).dims == FORCE_GAIN
    assert (20 * deg_s / Nm).dims == TORQUE_GAIN
    assert (8 / s).dims == RATE
    assert (3 * deg / s).dims == ANGULAR_VELOCITY


def test_arithmetic_of_one_dimension() -> None:
    """Sums convert to the left unit; scaling keeps the unit; comparisons compare SI values."""
    assert (5 * mm + 1 * m).value_si == pytest.approx(1.005)
    assert str(5 * mm + 1 * m) == "1005 mm"
    assert (2 * (3 * mm)).value_si == pytest.approx(0.006)
    assert -(3 * mm) == -3 * mm
    assert abs(-3 * mm) == 3 * mm
    assert 5 * mm < 1 * m
    assert (5 * mm).to(m) == pytest.approx(0.005)
    assert (180 * deg).value_si == math.pi


def test_adding_a_force_to_a_length_is_an_error() -> None:
    """5 mm + 2 N raises DimensionError, a TaskFileError and a TypeError, with the message."""
    with pytest.raises(DimensionError) as info:
        5 * mm + 2 * N
    e = info.value
    assert isinstance(e, TaskFileError) and isinstance(e, TypeError)
    assert e.first.message == "cannot add a force [N] to a length [mm]: 5 mm + 2 N"


def test_comparing_quantities_of_two_dimensions_is_an_error() -> None:
    """Ordering quantities of different dimensions is refused, not silently False."""
    with pytest.raises(DimensionError, match="cannot compare a length"):
        5 * mm < 2 * N  # noqa: B015


def test_converting_to_a_unit_of_another_dimension_is_an_error() -> None:
    """q.to(unit) needs the unit's dimension."""
    with pytest.raises(DimensionError, match="cannot convert a length"):
        (5 * mm).to(N)


@pytest.mark.parametrize(("given", "said"), [
    ("-5 mm/s", "not the text '-5 mm/s': in Python, write -5 * mm_s"),
    ("-0.005 m/s", "in Python, write -0.005 * m_s"),
    ("-3 cm/s", "in Python, write -30 * mm_s"),   # no cm in Python: the dimension's unit
    ("fast", "not the text 'fast': in Python a quantity is a number times a unit, such as "
             "5 * mm or -8 * mm_s"),
    ([1], "must be a quantity such as 5 * mm or -8 * mm_s, got list"),
])
def test_a_task_files_text_for_a_quantity_is_shown_as_python_writes_it(
        given: object, said: str) -> None:
    """A velocity given as the text '-5 mm/s' was told 'a quantity such as 5 * mm': a
    length, for a velocity. The text is read as a task file reads it and shown in Python."""
    from tests.api.helpers import small_task

    t, outs = small_task()
    with pytest.raises(DimensionError) as info:
        t.state("a").move(outs[2], given)  # type: ignore[arg-type]
    assert said in str(info.value)
    assert "a velocity setpoint must be a quantity" in str(info.value)


def test_a_text_for_a_quantity_of_known_dimension_is_shown_in_its_own_unit() -> None:
    from snapfit.api import ur5e
    from tests.api.helpers import shipped

    with pytest.raises(DimensionError, match=r"a control period must be a quantity, not the "
                                             r"text '1 ms': in Python, write 1 \* ms"):
        ur5e(limits=shipped().robot.limits, period="1 ms")  # type: ignore[arg-type]
