"""Hostile inputs (issue 11): each gives its pinned positioned error, or loads as the task.

The corpus is ``tests/bad_tasks/hostile/``: files read through ``dsl.load`` (bytes, so a
BOM, CRLF and a byte that is not UTF-8 reach the decoder), each with its mistake on its
first line. Inputs too big to keep in the repository (past the file-size and state-count
limits of ``dsl.limits``) are generated here. Rewrite with ``pytest --update-golden``.
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import pytest

import dsl
import dsl.checks
from dsl import limits
from dsl.errors import TaskFileError
from tests.dsl.bench_check import states_text
from tests.golden import assert_golden

ROOT = Path(__file__).resolve().parents[2]
CORPUS = ROOT / "tests" / "bad_tasks" / "hostile"
HOSTILE = sorted(CORPUS.iterdir())
SHIPPED = {".task": ROOT / "tasks" / "estop_button.task",
           ".yaml": ROOT / "tasks" / "estop_button.yaml"}


def _report(path: str) -> str:
    """The rendered errors, or for a file that loads the fact that it is the shipped task."""
    try:
        task, warnings = dsl.load_file_with_warnings(path)
    except TaskFileError as e:
        assert all(d.pos is not None for d in e.diagnostics)
        return str(e) + "\n"
    shipped = dsl.load(SHIPPED[Path(path).suffix])
    assert dsl.to_json(task) == dsl.to_json(shipped)
    return f"{path}: loads, {len(task.states)} states, {len(warnings)} warning(s), the " \
           f"same task as tasks/{SHIPPED[Path(path).suffix].name}\n"


def test_the_hostile_corpus_states_each_mistake_and_covers_both_syntaxes() -> None:
    """Every file names its mistake on its first line (after a BOM); both syntaxes occur."""
    firsts = [p.read_bytes().removeprefix(b"\xef\xbb\xbf").split(b"\n", 1)[0] for p in HOSTILE]
    assert all(line.startswith(b"# mistake: ") for line in firsts)
    assert {p.suffix for p in HOSTILE} == {".task", ".yaml"}


@pytest.mark.parametrize("path", HOSTILE, ids=[p.name for p in HOSTILE])
def test_each_hostile_file_gives_its_pinned_report(path: Path, request: pytest.FixtureRequest,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """Deep nesting, a BOM, CRLF, a non-UTF-8 byte, a long name: the exact pinned text."""
    monkeypatch.chdir(ROOT)
    rel = path.relative_to(ROOT).as_posix()
    assert_golden(f"dsl/hostile/{path.name}.txt", _report(rel), request)


def test_a_file_past_the_size_limit_is_refused_where_it_passes_it(
        tmp_path: Path, request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> None:
    """The shipped task followed by comment lines to MAX_FILE_BYTES + 1 bytes: refused
    before it is parsed, at the line and column of the first byte past the limit."""
    text = SHIPPED[".task"].read_text(encoding="utf-8")
    line = "# " + "x" * 97 + "\n"
    text += line * ((limits.MAX_FILE_BYTES - len(text)) // len(line) + 1)
    monkeypatch.chdir(tmp_path)
    Path("too_big.task").write_text(text, encoding="utf-8")
    start = time.perf_counter()
    report = _report("too_big.task")
    assert time.perf_counter() - start < 5.0
    assert_golden("dsl/hostile/generated_too_big.txt", report, request)


def test_one_state_more_than_the_limit_is_refused_at_that_state(
        request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> None:
    """One state past the limit: one error, at that state. The limit is lowered to 100 here,
    as the check is the same at any value and 20,001 states take tens of seconds to parse
    on a loaded CI machine (the figure at 20,000 states is in docs/language.md)."""
    monkeypatch.setattr(dsl.checks, "MAX_STATES", 100)
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(states_text(101, "task"), "many.task", "task")
    assert_golden("dsl/hostile/generated_too_many_states.txt", str(e.value) + "\n", request)
    dsl.load_text(states_text(100, "task"), "many.task", "task")


def test_many_errors_on_one_long_line_render_in_linear_time() -> None:
    """'hold a0 ... a4999' in a state, one 34 KB line: eleven errors (the first ten names,
    then one counting the rest: dsl.name_suggestions.unknown_in_list), found within the
    bound; and 5,000 errors along that line, each with its caret excerpt, render within it.
    Each excerpt once cleaned the whole line of control characters before cutting it
    down: 170 million characters, 29 s."""
    text = SHIPPED[".task"].read_text(encoding="utf-8")
    hold = "    hold x y phi theta psi\n"
    assert hold in text
    names = " ".join(f"a{i}" for i in range(5000))
    text = text.replace(hold, f"    hold x y phi theta psi {names}\n", 1)
    start = time.perf_counter()
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, "long_line.task", "task")
    assert time.perf_counter() - start < 5.0
    assert len(e.value.diagnostics) == 11
    first = e.value.diagnostics[0]
    assert first.pos is not None
    start = time.perf_counter()
    rendered = [dataclasses.replace(first, pos=dataclasses.replace(first.pos, col=col)).render()
                for col in range(first.pos.col, first.pos.col + 5000)]
    assert time.perf_counter() - start < 5.0
    assert all(len(line) < 200 for r in rendered for line in r.splitlines()[1:])
