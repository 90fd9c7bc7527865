"""The parser tables kept as JSON (dsl.parser_cache) make the very parser Lark builds.

A parser loaded from the cache must accept and reject exactly what a freshly built one
does, with the same trees and positions and the same expected tokens in its errors (the
readable syntax errors are made from those): checked on every task file shipped, every
bad task file of the error corpus, and expressions. The cache itself: a second start
loads instead of building, a damaged or foreign file is rebuilt, a changed grammar gets
other tables, and a cache folder that cannot be written costs only the speed.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from lark import Lark, Token, Tree
from lark.exceptions import UnexpectedInput
from lark.grammar import Rule
from lark.lexer import TerminalDef

from dsl import expression_parser
from dsl.parser_cache import ParserSpec, cached_parser, decode, encode, restored, stored
from dsl.text import parser as task_parser
from tests.paths import unwritable_folder

ROOT = Path(__file__).resolve().parents[2]
TASK_TEXTS = sorted([*ROOT.glob("tasks/*.task"), *ROOT.glob("tests/bad_tasks/*.task")])

EXPRESSIONS = [
    ("expression", "Fz < -5 N and elapsed > 0.2 s"),
    ("expression", "not (travel(z) < -2.5 mm or |Mpsi| >= 1 N m)"),
    ("transition", "Fz > 3 N -> push"),
    ("timeout", "after 3 s -> failed"),
    ("expression", "Fz < < 3"),
    ("transition", "Fz > 3 N push"),
    ("expression", "(Fz > 3 N"),
]


def _fresh_and_restored(spec: ParserSpec) -> tuple[Lark, Lark]:
    fresh = spec.build()
    doc = json.loads(json.dumps(stored(fresh)))
    return fresh, restored(doc, spec.options.get("postlex"))


def _shape(tree: Tree[Token]) -> list[Any]:
    """Every node and token with its position, in order (Tree equality ignores positions)."""
    out: list[Any] = []
    for node in tree.iter_subtrees_topdown():
        meta = node.meta
        out.append((node.data, getattr(meta, "line", None), getattr(meta, "column", None),
                    getattr(meta, "end_line", None), getattr(meta, "end_column", None)))
        out.extend((c.type, str(c), c.line, c.column, c.end_line, c.end_column)
                   for c in node.children if isinstance(c, Token))
        out.extend(None for c in node.children if c is None)
    return out


def _outcome(parser: Lark, text: str, **kw: Any) -> Any:
    try:
        return ("tree", _shape(parser.parse(text, **kw)))
    except UnexpectedInput as e:
        expected = sorted(getattr(e, "expected", None) or getattr(e, "allowed", None) or [])
        return ("error", type(e).__name__, e.line, e.column, expected,
                str(getattr(e, "token", "")))
    except task_parser.LayoutError as e:
        return ("layout", e.message, e.line, e.col)


def test_the_tables_survive_json_unchanged() -> None:
    for spec in (task_parser.parser_spec(), expression_parser.parser_spec()):
        parser = spec.build()
        data, memo = parser.memo_serialize([TerminalDef, Rule])
        doc = json.loads(json.dumps(stored(parser)))
        assert decode(doc["memo"]) == memo
        kept = {k: v for k, v in data["options"].items() if k not in ("postlex", "import_paths")}
        assert decode(doc["data"]) == {**data, "options": kept}


def test_a_restored_task_parser_parses_and_refuses_as_a_built_one() -> None:
    fresh, loaded = _fresh_and_restored(task_parser.parser_spec())
    assert len(TASK_TEXTS) > 50
    kinds = set()
    for path in TASK_TEXTS:
        text = path.read_text(encoding="utf-8")
        a, b = _outcome(fresh, text), _outcome(loaded, text)
        assert a == b, path.name
        kinds.add(a[0])
    assert kinds >= {"tree", "error"}  # both outcomes were compared


def test_a_restored_expression_parser_parses_and_refuses_as_a_built_one() -> None:
    fresh, loaded = _fresh_and_restored(expression_parser.parser_spec())
    kinds = set()
    for start, text in EXPRESSIONS:
        a, b = _outcome(fresh, text, start=start), _outcome(loaded, text, start=start)
        assert a == b, text
        kinds.add(a[0])
    assert kinds == {"tree", "error"}


def _counting(spec: ParserSpec) -> tuple[ParserSpec, list[int]]:
    builds: list[int] = []

    def build() -> Lark:
        builds.append(1)
        return spec.build()

    return ParserSpec(spec.name, spec.grammar_texts, spec.options, build), builds


def test_a_second_start_loads_the_tables_instead_of_building_them(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SNAPFIT_CACHE", str(tmp_path))
    spec, builds = _counting(expression_parser.parser_spec())
    first = cached_parser(spec)
    files = list(tmp_path.glob("parser-expressions-*.json"))
    assert builds == [1] and len(files) == 1
    second = cached_parser(spec)
    assert builds == [1]
    text = "Fz < -5 N and elapsed > 0.2 s"
    assert _shape(second.parse(text, start="expression")) == _shape(
        first.parse(text, start="expression"))
    assert not list(tmp_path.glob(".parser-*"))  # no temporary file left behind


@pytest.mark.parametrize("damage", ["", "{not json", '{"format": 999}', "[1, 2]",
                                    '{"format": 1, "data": {}, "memo": {}}'])
def test_a_damaged_or_foreign_cache_file_is_rebuilt(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, damage: str) -> None:
    monkeypatch.setenv("SNAPFIT_CACHE", str(tmp_path))
    spec, builds = _counting(expression_parser.parser_spec())
    cached_parser(spec)
    (path,) = tmp_path.glob("parser-expressions-*.json")
    path.write_text(damage, encoding="utf-8")
    parser = cached_parser(spec)
    assert builds == [1, 1]
    assert parser.parse("Fz > 3 N", start="expression") is not None
    assert json.loads(path.read_text(encoding="utf-8"))["format"] == 1  # written again


def test_a_changed_grammar_gets_other_tables(tmp_path: Path,
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SNAPFIT_CACHE", str(tmp_path))
    spec = expression_parser.parser_spec()
    changed_text = spec.grammar_texts[0] + "\n// a comment changes the text\n"
    changed = ParserSpec(spec.name, (changed_text,), spec.options,
                         lambda: Lark(changed_text, **spec.options))
    cached_parser(spec)
    cached_parser(changed)
    assert len(list(tmp_path.glob("parser-expressions-*.json"))) == 2


def test_an_unwritable_cache_costs_only_the_speed(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SNAPFIT_CACHE", str(unwritable_folder(tmp_path) / "snapfit"))
    spec, builds = _counting(expression_parser.parser_spec())
    assert cached_parser(spec).parse("Fz > 3 N", start="expression") is not None
    assert cached_parser(spec) is not None
    assert builds == [1, 1]


def test_values_json_cannot_carry_are_refused_not_guessed() -> None:
    with pytest.raises(ValueError):
        encode({"__tuple__": [1]})
    with pytest.raises(ValueError):
        encode(object())
    assert decode(encode({1: (2, "a"), "k": [None, 1.5]})) == {1: (2, "a"), "k": [None, 1.5]}
