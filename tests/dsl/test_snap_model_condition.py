"""``snap(model="FILE")``: the one literal text of the expression language, read in both
syntaxes and the builder into one node, written back as it was read, and refused with a
position wherever else a text stands."""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from dsl.errors import SourcePos, TaskFileError
from dsl.expression_parser import parse_expression, parse_transition
from dsl.expression_tree import Call, Keyword
from snapfit.api import Fz, N, ms, snap

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "tasks" / "estop_button.task"


@pytest.mark.parametrize("text", [
    'snap(model="models/snap.json")',
    'snap(model="a (b).json") or Fz > 3 N',
    'snap(model="quote \\" and backslash \\\\.json")',
    'not snap(model="m.json") and time_in_state > 1 s',
])
def test_the_model_text_reads_back_to_itself(text: str) -> None:
    """to_text() of the parsed condition is the text, and parses to the same tree."""
    e = parse_expression(text)
    assert e.to_text() == text
    assert parse_expression(e.to_text()) == e


def test_the_keyword_holds_the_unquoted_path_at_the_quote() -> None:
    e, target = parse_transition('snap(model="models/snap.json") -> lift',
                                 SourcePos("t.task", 7, 11))
    assert isinstance(e, Call) and isinstance(e.args[0], Keyword)
    kw = e.args[0]
    assert (kw.name, kw.value) == ("model", "models/snap.json")
    assert kw.pos == SourcePos("t.task", 7, 22)  # the opening quote
    assert target.name == "lift"


@pytest.mark.parametrize(("text", "col", "words"), [
    ('snap("models/snap.json")', 6, "only names a model file"),
    ("Fz = 3 N", 4, "write '=='"),
    ('snap(model=3 N)', 12, "a text in double quotes"),
    ('snap(model="a\\q.json")', 14, "invalid text"),
])
def test_a_text_elsewhere_is_a_positioned_parse_error(text: str, col: int, words: str) -> None:
    with pytest.raises(TaskFileError) as info:
        parse_expression(text, SourcePos("t.task", 3, 1))
    d = info.value.diagnostics[0]
    assert words in d.message
    assert d.pos == SourcePos("t.task", 3, col)


@pytest.mark.parametrize(("condition", "words"), [
    ('snap(file="m.json")', "snap() has no keyword 'file'"),
    ('snap(Fz, model="m.json")', "takes the model file alone"),
    ('abs(model="m.json") > 1 N', "abs() takes no keyword argument"),
    ('snap(model=" ")', "the model file of snap() is empty"),
])
def test_the_checks_allow_a_text_only_as_the_model_of_snap(
        condition: str, words: str, tmp_path: Path) -> None:
    text = SHIPPED.read_text(encoding="utf-8")
    old = 'until snap(model="models/snap.json") -> seat'
    assert old in text
    path = tmp_path / "t.task"
    path.write_text(text.replace(old, f"until {condition} -> seat"), encoding="utf-8")
    with pytest.raises(TaskFileError) as info:
        dsl.load(path)
    d = info.value.diagnostics[0]
    assert words in d.message, d.render()
    assert d.pos is not None and d.pos.file == str(path)
    assert d.key_path == "states.push.until[0]"


def test_both_syntaxes_and_the_builder_give_one_node() -> None:
    """The shipped .task and its YAML twin hold the same condition; the builder's
    snap(model=...) is that node too."""
    from_task = dsl.load(SHIPPED).states["push"].transitions[0].condition
    from_yaml = dsl.load(SHIPPED.with_suffix(".yaml")).states["push"].transitions[0].condition
    built = snap(model="models/snap.json").node
    assert from_task == from_yaml == built
    assert built.to_text() == 'snap(model="models/snap.json")'


def test_the_builder_refuses_a_model_with_threshold_arguments() -> None:
    with pytest.raises(TypeError, match="takes the model file alone"):
        snap(Fz, 8 * N, 20 * ms, model="m.json")
    with pytest.raises(TypeError, match="needs the drop and the window"):
        snap(Fz)
