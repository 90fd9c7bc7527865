"""Golden files: the parsed model of every shipped task, and the text of every bad-input error.

Paths in the golden text are repo-relative, so the files do not depend on the checkout.
Rewrite them with ``pytest --update-golden`` and review the diff.
"""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from dsl.errors import TaskFileError
from dsl.yaml.front import parse_yaml
from tests.golden import assert_distinct_mistakes, assert_golden

ROOT = Path(__file__).resolve().parents[2]
TASKS = sorted((ROOT / "tasks").glob("*.yaml"))
BAD = sorted((ROOT / "tests" / "bad_tasks").glob("*.yaml"))


def _rel(path: Path) -> str:
    return path.relative_to(ROOT).as_posix()


@pytest.mark.parametrize("path", TASKS, ids=[p.stem for p in TASKS])
def test_parsed_model_of_each_shipped_task_is_pinned(path: Path,
                                                     request: pytest.FixtureRequest) -> None:
    """The JSON dump of each tasks/*.yaml, as the YAML front end builds it, is pinned."""
    task, _ = parse_yaml(path.read_text(encoding="utf-8"), _rel(path))
    assert_golden(f"dsl/tasks/{path.stem}.json", dsl.to_json(task) + "\n", request)


@pytest.mark.parametrize("path", TASKS, ids=[p.stem for p in TASKS])
def test_each_shipped_task_passes_every_check_without_warnings(path: Path) -> None:
    """Shipped tasks load with no error and no warning."""
    _, warnings = dsl.load_with_warnings(path.read_text(encoding="utf-8"), _rel(path))
    assert [w.render() for w in warnings] == []


def test_the_bad_input_corpus_covers_at_least_22_mistakes() -> None:
    """Each corpus file states its one mistake on its first line; the mistakes differ."""
    assert_distinct_mistakes(BAD, 22)


def _report(path: Path) -> str:
    text = path.read_text(encoding="utf-8")
    try:
        _, warnings = dsl.load_with_warnings(text, _rel(path))
    except TaskFileError as e:
        assert not path.stem.startswith("warn_"), "a warn_ file must load"
        return str(e) + "\n"
    assert path.stem.startswith("warn_"), "a file that loads must be named warn_*"
    assert warnings, "a warn_ file must give a warning"
    return "\n".join(w.render() for w in warnings) + "\n"


@pytest.mark.parametrize("path", BAD, ids=[p.stem for p in BAD])
def test_each_bad_task_gives_its_pinned_message(path: Path, request: pytest.FixtureRequest) -> None:
    """Every bad input gives the exact rendered text pinned in its golden file (errors
    raise TaskFileError; warn_* files load and give warnings)."""
    assert_golden(f"dsl/bad_tasks/{path.stem}.txt", _report(path), request)
