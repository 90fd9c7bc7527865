"""dsl.expression_parser: expression text -> AST, positions, and plain parse errors."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from lark import Lark

import dsl
from dsl.errors import SourcePos, TaskFileError
from dsl.expression_parser import parse_expression, parse_timeout, parse_transition
from dsl.expression_tree import BinOp, BoolOp, Call, Compare, Expr, Name, Neg, Not, Num
from dsl.units import FORCE, LENGTH, UNITS, parse_unit

GRAMMAR = Path(dsl.__file__).parent / "expressions.lark"


@pytest.mark.parametrize(
    "text",
    [
        "abs(error(z)) < 0.5 mm and abs(error(y)) < 0.5 mm and abs(error(psi)) < 0.2 deg",
        "Fz > 5 N",
        "travel(z) < -15 mm",
        "snap(Fz, 8 N, 20 ms)",
        "Mpsi > 1 N m or time_in_state > 2 s",
        "not (z < 6 mm and Fz > 5 N)",
        "phi + theta",
        "-x * y - z / 2",
        "x - (y - z)",
        "g > 20 deg/s/(N m)",
        "max(Fx, Fy) >= 3 N",
        "z == 0 mm",
        "z != 1 mm",
    ],
)
def test_canonical_text_reads_back_to_itself(text: str) -> None:
    """For canonical text, to_text(parse(t)) == t: the golden files show what was written."""
    assert parse_expression(text).to_text() == text


def test_precedence_or_below_and_below_not_below_comparison() -> None:
    """``a or b and not c < 1`` groups as ``a or (b and (not (c < 1)))``."""
    e = parse_expression("a or b and not c < 1")
    assert isinstance(e, BoolOp) and e.op == "or"
    right = e.operands[1]
    assert isinstance(right, BoolOp) and right.op == "and"
    assert isinstance(right.operands[1], Not)
    assert isinstance(right.operands[1].operand, Compare)


def test_arithmetic_is_left_associative_and_unary_minus_binds_tightest() -> None:
    """``a - b - c`` is ``(a - b) - c``; ``-a * b`` is ``(-a) * b``."""
    e = parse_expression("a - b - c")
    assert isinstance(e, BinOp) and isinstance(e.left, BinOp) and e.right == Name(id="c")
    e = parse_expression("-a * b")
    assert isinstance(e, BinOp) and isinstance(e.left, Neg)


def test_and_chains_flatten_into_one_node() -> None:
    """``a and b and c`` is one BoolOp with three operands, as the runtime evaluates it."""
    e = parse_expression("a and b and c")
    assert isinstance(e, BoolOp) and len(e.operands) == 3


def test_numbers_carry_si_value_dims_and_the_written_unit() -> None:
    """``0.5 mm`` is 0.0005 m, a length, written as 0.5 mm."""
    e = parse_expression("z < 0.5 mm")
    assert isinstance(e, Compare) and isinstance(e.right, Num)
    assert (e.right.value_si, e.right.dims, e.right.unit_text, e.right.written) == (
        0.0005, LENGTH, "mm", 0.5)


def test_a_unit_with_a_blank_is_read_whole() -> None:
    """``1 N m`` is one torque literal, and ``and`` after a unit stays an operator."""
    e = parse_expression("Mpsi > 1 N m and Fz > 2 N")
    assert isinstance(e, BoolOp)
    first = e.operands[0]
    assert isinstance(first, Compare) and isinstance(first.right, Num)
    assert first.right.unit_text == "N m"


def test_positions_are_file_positions_of_the_text() -> None:
    """Node positions are offset by where the text sits in the file."""
    e = parse_expression("Fz > 5 N", SourcePos("t.yaml", 7, 10))
    assert isinstance(e, Compare)
    assert e.left.pos == SourcePos("t.yaml", 7, 10)
    assert e.pos == SourcePos("t.yaml", 7, 13)
    assert e.right.pos == SourcePos("t.yaml", 7, 15)


def test_transition_and_timeout_forms_give_the_target_and_its_position() -> None:
    """``COND -> STATE`` and ``TIME -> STATE`` return the target with its position."""
    cond, target = parse_transition("Fz > 4 N -> y_search", SourcePos("t", 3, 5))
    assert cond.to_text() == "Fz > 4 N"
    assert (target.name, target.pos) == ("y_search", SourcePos("t", 3, 17))
    num, target = parse_timeout("3 s -> failed")
    assert (num.value_si, target.name) == (3.0, "failed")


def test_literals_are_not_dimension_checked_by_the_parser() -> None:
    """Typing is dsl.signal_typing' job: the parser reads ``Fz > 10`` without complaint."""
    e = parse_expression("Fz > 10")
    assert isinstance(e, Compare) and isinstance(e.right, Num) and e.right.dims == (0, 0, 0, 0)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("Fz = 4 N", "<text>:1:4: error: '=' is not an operator here; write '==' to test "
                     "equality"),
        ("a && b", "<text>:1:3: error: write 'and' to join conditions"),
        ("Fz > 4 N and", "<text>:1:13: error: the text ends after 'and'; something must "
                         "follow it"),
        ("Fz >", "<text>:1:5: error: the text ends after '>'; something must follow it"),
        ("abs(z < 1 mm", "<text>:1:4: error: '(' is never closed\n"
                         "    hint: unbalanced parentheses: add the missing ')'"),
        ("z < 1 mm)", "<text>:1:9: error: ')' has no matching '('"),
        ("x < < 3", "<text>:1:5: error: unexpected '<'; expected '(', '-', a name, a number"),
        ("Fz > 3 mM", "<text>:1:8: error: unknown unit 'mM' (did you mean 'mm'?); units are "
                      "m, cm, mm, um, kg, g, s, ms, rad, deg, N, mN, kN, Nm, Nmm, Hz, and their "
                      "products and quotients (N m, mm/s, mm/s^2)"),
        ("", "<text>:1:1: error: empty text; expected an expression"),
    ],
)
def test_parse_errors_are_plain_messages_with_line_and_column(text: str, message: str) -> None:
    """Common mistakes become one plain message at the right line and column."""
    with pytest.raises(TaskFileError) as e:
        parse_expression(text)
    assert str(e.value) == message


def test_a_transition_without_arrow_says_how_it_is_written() -> None:
    """A condition alone where a transition is expected names the form to use."""
    with pytest.raises(TaskFileError) as e:
        parse_transition("Fz > 4 N")
    assert str(e.value) == ("<text>:1:9: error: '->' is missing: this must be a transition, "
                            "written 'CONDITION -> STATE'")


def test_error_positions_follow_the_start_position() -> None:
    """Errors point into the file, not into the string."""
    with pytest.raises(TaskFileError) as e:
        parse_expression("Fz = 4 N", SourcePos("t.yaml", 12, 9))
    assert e.value.first.pos == SourcePos("t.yaml", 12, 12)


def test_the_unit_terminal_knows_only_real_unit_symbols_after_a_blank() -> None:
    """The unit symbols the UNIT terminal accepts after a blank (``N m``) all exist."""
    text = GRAMMAR.read_text()
    words = re.search(r"\(\?=\(([^)]*)\)", text)
    assert words is not None
    for word in words.group(1).split("|"):
        assert word in UNITS


def test_expression_rules_can_be_imported_by_another_grammar() -> None:
    """The compact .task grammar can reuse ``expr`` through ``%import``."""
    grammar = 'start: "until" expr\n%import expressions (expr, WS)\n%ignore WS\n'
    parser = Lark(grammar, parser="lalr", import_paths=[str(GRAMMAR.parent)])
    tree = parser.parse("until Fz > 5 N and z < 3 mm")
    assert tree.data == "start"


# --- round trip: parse(to_text(e)) == e -----------------------------------------------------

_UNITS = ["", "mm", "N", "N m", "deg/s", "ms", "deg/s/(N m)"]


def _num(value: float, unit: str) -> Num:
    scale, dims = parse_unit(unit)
    return Num(value_si=value * scale, unit_text=unit, dims=dims, written=value)


_names = st.sampled_from(["x", "z", "Fz", "Mpsi", "time_in_state", "a_1", "android", "order"])
_leaves = st.one_of(
    st.builds(Name, id=_names),
    st.builds(_num, st.floats(min_value=0, max_value=1e9, allow_nan=False),
              st.sampled_from(_UNITS)),
)


def _extend(kids: st.SearchStrategy[Expr]) -> st.SearchStrategy[Expr]:
    return st.one_of(
        st.builds(Neg, operand=kids),
        st.builds(Not, operand=kids),
        st.builds(BinOp, op=st.sampled_from(["+", "-", "*", "/"]), left=kids, right=kids),
        st.builds(Compare, op=st.sampled_from(["<", "<=", ">", ">=", "==", "!="]),
                  left=kids, right=kids),
        st.builds(BoolOp, op=st.sampled_from(["and", "or"]),
                  operands=st.lists(kids, min_size=2, max_size=3).map(tuple)),
        st.builds(Call, fn=st.sampled_from(["abs", "snap", "f"]),
                  args=st.lists(kids, max_size=3).map(tuple)),
    )


@settings(max_examples=300)
@given(st.recursive(_leaves, _extend, max_leaves=12))
def test_parse_of_to_text_is_the_same_tree(e: Expr) -> None:
    """parse(to_text(e)) == e for any tree: brackets and units are printed faithfully."""
    assert parse_expression(e.to_text()) == e


def test_force_literal_dims() -> None:
    """``8 N`` inside a call argument list is a force literal."""
    e = parse_expression("snap(Fz, 8 N, 20 ms)")
    assert isinstance(e, Call) and isinstance(e.args[1], Num) and e.args[1].dims == FORCE
