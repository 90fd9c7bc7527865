"""dsl.units: quantity text -> SI value and dimension, and back."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

import dsl
from dsl import units as u
from dsl.errors import TaskFileError
from dsl.units import UnitError, parse_quantity

ROOT = Path(__file__).resolve().parents[2]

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
        "rad, deg, N, mN, kN, Nm, Nmm, Hz, and their products and quotients "
        "(N m, mm/s, mm/s^2)")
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


# A unit written with a sign that is not ASCII: what each says (dsl.units.non_ascii_sign).
_SIGNS = [
    ("5 µm", "'µm' is written 'um': units are ASCII letters, 'u' for micro"),
    ("5 μm", "'μm' is written 'um': units are ASCII letters, 'u' for micro"),  # Greek mu
    ("5°", "'°' is written 'deg': units are ASCII letters ('90 deg', '2 deg/s')"),
    ("5 mm/°", "'°' is written 'deg': units are ASCII letters ('90 deg', '2 deg/s')"),
    ("1 N·m", "'N·m' is written 'N m': a product of units is a blank or '*'"),
    ("2 µs", "'µs' is 'us' in ASCII, which is no unit either: unknown unit 'us' (times are "
             "in s or ms: 1 us is 0.001 ms); units are m, cm, mm, um, kg, g, s, ms, rad, deg, "
             "N, mN, kN, Nm, Nmm, Hz, and their products and quotients (N m, mm/s, mm/s^2)"),
    # A power in superscript digits: '^' and the digits.
    ("9.81 m/s²", "'s²' is written 's^2': units are ASCII letters, and a power is '^' "
                  "('m/s^2', 's^-1')"),
    ("5 mm/s²", "'s²' is written 's^2': units are ASCII letters, and a power is '^' "
                "('m/s^2', 's^-1')"),
    ("2 rad/s²", "'s²' is written 's^2': units are ASCII letters, and a power is '^' "
                 "('m/s^2', 's^-1')"),
    ("3 m²", "'m²' is written 'm^2': units are ASCII letters, and a power is '^' "
             "('m/s^2', 's^-1')"),
    ("8 s⁻¹", "'s⁻¹' is written 's^-1': units are ASCII letters, and a power is '^' "
              "('m/s^2', 's^-1')"),
    ("1 N/(mm s)²", "'²' is written '^2': units are ASCII letters, and a power is '^' "
                    "('m/s^2', 's^-1')"),
    # The superscript after a '^' was "unexpected '^'": now at the superscript.
    ("5 m^²", "'m^²' is written 'm^2': units are ASCII letters, and a power is '^' "
              "('m/s^2', 's^-1')"),
    ("5 mm/s ^ ²", "'s^²' is written 's^2': units are ASCII letters, and a power is '^' "
                   "('m/s^2', 's^-1')"),
    ("8 s^⁻¹", "'s^⁻¹' is written 's^-1': units are ASCII letters, and a power is '^' "
               "('m/s^2', 's^-1')"),
    ("1 N/(mm s)^²", "'^²' is written '^2': units are ASCII letters, and a power is '^' "
                     "('m/s^2', 's^-1')"),
    # The other products, and a minus sign where a power's '-' goes.
    ("1 N×m", "'N×m' is written 'N m': a product of units is a blank or '*'"),
    ("1 N∙m", "'N∙m' is written 'N m': a product of units is a blank or '*'"),
    # Blanks around the sign were "unexpected character '×'" after it: the same message.
    ("1 N × m", "'N×m' is written 'N m': a product of units is a blank or '*'"),
    ("1 N· m", "'N·m' is written 'N m': a product of units is a blank or '*'"),
    ("8 s^−1", "'−' (a minus sign) is written '-' in ASCII ('-5 mm', 's^-1', 'z - 2 mm')"),
]
_SIGN_BASE = (ROOT / "tests" / "bad_tasks" / "warn_output_left_out_task.task").read_text()


def _sign_texts(quantity: str) -> dict[str, tuple[str, str]]:
    """The base task with ``quantity`` in a condition and in a quantity of each syntax:
    name -> (text, syntax)."""
    yaml_text = dsl.write_yaml(dsl.load_text(_SIGN_BASE, "t.task", "task"))
    return {
        "task condition": (_SIGN_BASE.replace("Fz > 4 N", f"travel(z) > {quantity}"), "task"),
        "task quantity": (_SIGN_BASE.replace("uniform(-5 mm", f"uniform(-{quantity}"), "task"),
        "yaml condition": (yaml_text.replace("Fz > 4 N", f"travel(z) > {quantity}"), "yaml"),
        "yaml quantity": (yaml_text.replace("uniform: [-5 mm", f"uniform: [-{quantity}"),
                          "yaml"),
    }


@pytest.mark.parametrize("where", ["task condition", "task quantity", "yaml condition",
                                   "yaml quantity"])
@pytest.mark.parametrize(("quantity", "says"), _SIGNS, ids=[q for q, _ in _SIGNS])
def test_a_unit_sign_that_is_not_ascii_says_the_ascii_unit_at_the_sign(
        quantity: str, says: str, where: str) -> None:
    """'5 µm', '5°', '1 N·m' were "unexpected character 'µ'; expected ..." in .task and
    "unexpected 'µ' in unit" in YAML: each now names the ASCII spelling, at the sign."""
    text, syntax = _sign_texts(quantity)[where]
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, f"t.{syntax}", syntax)
    [d] = e.value.diagnostics
    assert d.message == says
    sign = next(c for c in quantity if not c.isascii())
    assert d.pos is not None and d.source_line[d.pos.col - 1] == sign


def test_a_sign_where_no_unit_is_stays_an_unexpected_character() -> None:
    """'µ' in a name (after a keyword, no number before it) is no unit: the plain error."""
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(_SIGN_BASE.replace("    move z at -8 mm/s\n",
                                         "    move z at -8 mm/s\n    free µx\n"),
                      "t.task", "task")
    assert e.value.diagnostics[0].message.startswith("unexpected character 'µ'; expected")
    # '×' with blanks after it and a name, no unit, next: perhaps a '*' of a quantity and
    # a name, not a product of units; the plain error, not "'N×Fz' is written 'N Fz'".
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(_SIGN_BASE.replace("Fz > 4 N", "Fz > 4 N × Fz"), "t.task", "task")
    assert e.value.diagnostics[0].message.startswith("unexpected character '×'; expected")


@pytest.mark.parametrize("where", ["task condition", "task quantity", "yaml condition",
                                   "yaml quantity"])
def test_a_minus_sign_before_a_number_says_the_ascii_minus_at_the_sign(where: str) -> None:
    """'−5 mm' (U+2212, as a word processor writes it) was "unexpected character '−'" in
    .task and "expected a number with a unit, e.g. '10 mm', got '−5 mm'" in YAML."""
    yaml_text = dsl.write_yaml(dsl.load_text(_SIGN_BASE, "t.task", "task"))
    text, syntax = {
        "task condition": (_SIGN_BASE.replace("Fz > 4 N", "travel(z) > −5 mm"), "task"),
        "task quantity": (_SIGN_BASE.replace("uniform(-5 mm", "uniform(−5 mm"), "task"),
        "yaml condition": (yaml_text.replace("Fz > 4 N", "travel(z) > −5 mm"), "yaml"),
        "yaml quantity": (yaml_text.replace("uniform: [-5 mm", "uniform: [−5 mm"), "yaml"),
    }[where]
    assert "−5 mm" in text
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, f"t.{syntax}", syntax)
    [d] = e.value.diagnostics
    assert d.message == "'−' (a minus sign) is written '-' in ASCII ('-5 mm', 's^-1', 'z - 2 mm')"
    assert d.pos is not None and d.source_line[d.pos.col - 1] == "−"


def test_a_superscript_where_no_unit_is_stays_an_unexpected_character() -> None:
    """'Fz²' in a condition squares no unit: the plain error, not a unit's spelling; a
    superscript minus alone is no power, said so."""
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(_SIGN_BASE.replace("Fz > 4 N", "Fz² > 4 N"), "t.task", "task")
    assert e.value.diagnostics[0].message.startswith("unexpected character '²'")
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(_SIGN_BASE.replace("Fz > 4 N", "Fz^² > 4 N"), "t.task", "task")
    assert e.value.diagnostics[0].message.startswith("unexpected character '^'")
    with pytest.raises(UnitError) as u:
        parse_quantity("8 s⁻")
    assert (u.value.message, u.value.offset) == (
        "'s⁻' is no power: a power of a unit is '^' and a whole number ('m/s^2', 's^-1')", 3)


@pytest.mark.parametrize(("quantity", "says", "offset"), [
    ("20 µm", "'µm' is written 'um': units are ASCII letters, 'u' for micro", 3),
    ("20 N×m", "'N×m' is written 'N m': a product of units is a blank or '*'", 4),
    ("20 N × m", "'N×m' is written 'N m': a product of units is a blank or '*'", 5),
    ("20 m/s²", "'s²' is written 's^2': units are ASCII letters, and a power is '^' "
                "('m/s^2', 's^-1')", 6),
    ("20 m^²", "'m^²' is written 'm^2': units are ASCII letters, and a power is '^' "
               "('m/s^2', 's^-1')", 5),
])
def test_a_param_on_the_command_line_says_the_ascii_unit_too(quantity: str, says: str,
                                                              offset: int) -> None:
    """--param and --vary read their values with parse_quantity: the same message, at the
    sign ('20 m^²' and '20 N × m' were "unexpected '^' in unit" and "unexpected '×'")."""
    with pytest.raises(UnitError) as e:
        parse_quantity(quantity)
    assert (e.value.message, e.value.offset) == (says, offset)
    assert not quantity[offset].isascii()


@pytest.mark.parametrize("condition", ["abs(z)² > 4 mm", "(z + 1 mm)² > 4 mm"])
def test_a_power_after_a_call_or_an_expression_is_no_unit_hint(condition: str) -> None:
    """Any ')' counted as the end of a unit group, so 'abs(z)²' was told to write '^2',
    which a condition refuses after ')': only a group of units ('(mm s)²') gets the hint."""
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(_SIGN_BASE.replace("Fz > 4 N", condition), "t.task", "task")
    assert e.value.diagnostics[0].message.startswith("unexpected character '²'")


@pytest.mark.parametrize(("word", "meant"), [("mms", "mm/s"), ("degs", "deg/s"),
                                            ("Nms", "N m/s"), ("NM", "Nm"), ("mmm", "mm")])
def test_a_compound_unit_written_without_its_separators_is_suggested(word: str,
                                                                     meant: str) -> None:
    """'-40 mms' meant mm/s, not ms (the closest symbol): a word that is a common compound
    unit with its '/', '^' and blanks left out is suggested as that unit first, after a
    slip of the shift key."""
    with pytest.raises(u.UnitError) as e:
        u.parse_quantity(f"3 {word}")
    assert e.value.message.startswith(f"unknown unit '{word}' (did you mean '{meant}'?)")


@pytest.mark.parametrize("unit", u.COMPOUND_UNITS)
def test_every_compound_unit_suggested_reads(unit: str) -> None:
    u.parse_quantity(f"1 {unit}")
