"""Golden files: the exact rendered text of every mistake in tests/bad_tasks/*.task.

Paths in the golden text are repo-relative. Rewrite with ``pytest --update-golden``.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from dsl.errors import TaskFileError
from tests.golden import assert_distinct_mistakes, assert_golden

ROOT = Path(__file__).resolve().parents[2]
BAD = sorted((ROOT / "tests" / "bad_tasks").glob("*.task"))


def _rel(path: Path) -> str:
    return path.relative_to(ROOT).as_posix()


def test_the_task_corpus_covers_at_least_15_different_mistakes() -> None:
    """Each .task corpus file states its one mistake on its first line; the mistakes differ."""
    assert_distinct_mistakes(BAD, 15)


def _report(path: Path) -> str:
    try:
        _, warnings = dsl.load_with_warnings(path.read_text(encoding="utf-8"), _rel(path),
                                             syntax="task")
    except TaskFileError as e:
        assert not path.stem.startswith("warn_"), "a warn_ file must load"
        assert all(d.pos is not None for d in e.diagnostics)
        return str(e) + "\n"
    assert path.stem.startswith("warn_"), "a file that loads must be named warn_*"
    assert warnings, "a warn_ file must give a warning"
    return "\n".join(w.render() for w in warnings) + "\n"


@pytest.mark.parametrize("path", BAD, ids=[p.stem for p in BAD])
def test_each_bad_task_file_gives_its_pinned_message(path: Path,
                                                     request: pytest.FixtureRequest) -> None:
    """Every bad .task input gives the exact text pinned in tests/golden/dsl_task/bad_tasks/
    (errors raise TaskFileError with positions; warn_* files load and give warnings)."""
    assert_golden(f"dsl_task/bad_tasks/{path.stem}.txt", _report(path), request)
