"""dsl.signal_typing: the names a condition may read, and dimensional typing of expressions."""

from __future__ import annotations

from pathlib import Path

import pytest

from dsl import units as u
from dsl.dimension_rules import BOOL
from dsl.errors import TaskFileError
from dsl.expression_parser import parse_expression
from dsl.load import load_text
from dsl.model import Task
from dsl.signal_typing import expr_dims, output_dims, signal_dims

MINIMAL = Path(__file__).parent / "data" / "minimal.yaml"


@pytest.fixture(scope="module")
def task() -> Task:
    text = MINIMAL.read_text().replace(
        "outputs: [x, y, z, phi, theta, psi]",
        'outputs: [x, y, z, phi, theta, psi, {tilt: "phi + theta"}, {area: "x * y"}]')
    return load_text(text, "minimal.yaml")


def test_output_dims_follow_the_coordinates(task: Task) -> None:
    """Translations are lengths, ZYX angles are angles, expressions combine them."""
    dims = output_dims(task)
    assert dims["z"] == u.LENGTH and dims["psi"] == u.ANGLE
    assert dims["tilt"] == u.ANGLE and dims["area"] == (2, 0, 0, 0)


def test_signals_are_outputs_forces_moments_and_time(task: Task) -> None:
    """F<out> along length outputs, M<out> about angle outputs, and the two clocks."""
    sig = signal_dims(task)
    assert sig["Fz"] == u.FORCE and sig["Mpsi"] == u.TORQUE and sig["Mtilt"] == u.TORQUE
    assert "Fpsi" not in sig and "Marea" not in sig and "Farea" not in sig
    assert sig["time_in_state"] == u.TIME and sig["time"] == u.TIME


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("Fz > 4 N", BOOL),
        ("abs(error(z))", u.LENGTH),
        ("travel(psi)", u.ANGLE),
        ("snap(Fz, 8 N, 20 ms)", BOOL),
        ("snap(Mpsi, 0.1 N m, 20 ms) or time > 3 s", BOOL),
        ("max(Fx, Fy)", u.FORCE),
        ("z / time_in_state", u.VELOCITY),
        ("Fz * z", u.TORQUE),
        ("not (z < 1 mm)", BOOL),
    ],
)
def test_expr_dims_types_well_formed_expressions(task: Task, text: str,
                                                 expected: u.Dims | str) -> None:
    """expr_dims gives the dimension of a quantity and 'bool' for a condition."""
    assert expr_dims(parse_expression(text), task) == expected


SIGNALS = ("x, y, z, phi, theta, psi, tilt, area, Fx, Fy, Fz, Mphi, Mtheta, Mpsi, Mtilt, "
           "time_in_state, time")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("Fz > 4 mm", "'Fz > 4 mm' compares a force [N] with a length [mm]"),
        ("Fz > 10", "Fz is a force; give the number a unit, e.g. 10 N"),
        ("abs(error(z)) < 0.5", "abs(error(z)) is a length; give the number a unit, e.g. 0.5 mm"),
        ("z + psi > 1 mm", "'z + psi' adds an angle [deg] to a length [mm]"),
        ("z and Fz > 1 N", "'and' joins conditions; 'z' is a length [mm]"),
        ("not z", "'not' joins conditions; 'z' is a length [mm]"),
        ("Fzz > 1 N", "unknown signal 'Fzz' (did you mean 'Fz'?); signals are x, y, z, phi, "
                      "theta, psi, tilt, area, Fx, Fy, Fz, Mphi, Mtheta, Mpsi, Mtilt, "
                      "time_in_state, time"),
        # The force's twin for an angle output: by spelling the output psi (a position).
        ("Fpsi > 1 N m", "unknown signal 'Fpsi' (did you mean 'Mpsi'? a moment about an angle "
                         "output is M<output>); signals are " + SIGNALS),
        ("Mz > 1 N", "unknown signal 'Mz' (did you mean 'Fz'? a force along a length output "
                     "is F<output>); signals are " + SIGNALS),
        ("travel(Fz) > 1 mm", "unknown output 'Fz' (did you mean 'z'?); outputs are x, y, z, "
                              "phi, theta, psi, tilt, area"),
        ("travel(z, y) > 1 mm", "travel() takes one output name, e.g. travel(z)"),
        ("snap(z, 1 N, 20 ms)", "snap() watches a force or a torque; 'z' is a length [mm]"),
        ("snap(Fz, 1 N m, 20 ms)", "the drop of snap() must be a force [N] like 'Fz'; got a "
                                   "torque [N m]"),
        ("snap(Fz, 1 N, 20 mm)", "the window of snap() is a time [s]; got a length [mm]"),
        ("sqrt(z) > 1 mm", "unknown function 'sqrt'; functions are abs, min, max, travel, "
                           "error, snap, rate, stalled, entries"),
        ("min(z, Fz) > 1 mm", "'min(z, Fz)' mixes a length [mm] and a force [N]"),
        ("(z < 1 mm) < (y < 1 mm)", "'<' compares quantities; '(z < 1 mm) < (y < 1 mm)' "
                                    "compares a condition with a condition"),
        # A unit with no number before it reads as a name: the unit's rule is the hint.
        ("rate(z) > 8 /s * 1 mm", "unknown signal 's' ('s' is a unit, read here as a name: a "
                                  "unit follows its number, '8 Hz' for a rate, '5 mm/s', "
                                  "'2 N m'); signals are " + SIGNALS),
    ],
)
def test_ill_typed_expressions_raise_with_plain_messages(task: Task, text: str,
                                                         message: str) -> None:
    """Typing errors name the dimensions in words, or the valid choices."""
    with pytest.raises(TaskFileError) as e:
        expr_dims(parse_expression(text), task)
    assert e.value.first.message == message
