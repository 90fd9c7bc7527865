"""Golden files: text a person reads (model dumps, error messages), pinned under tests/golden/.

``assert_golden(name, text, request)`` compares ``text`` with ``tests/golden/<name>``;
``pytest --update-golden`` rewrites the file instead. The flag is the only way to change a
golden file, so every change shows up in review as a diff.
"""

from __future__ import annotations

import difflib
from pathlib import Path

import pytest

GOLDEN_DIR = Path(__file__).parent / "golden"


def assert_golden(name: str, text: str, request: pytest.FixtureRequest) -> None:
    """Assert ``text`` equals the golden file ``name`` (a path under tests/golden/)."""
    path = GOLDEN_DIR / name
    if request.config.getoption("--update-golden"):
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        return
    if not path.exists():
        pytest.fail(f"golden file tests/golden/{name} is missing; run pytest --update-golden")
    expected = path.read_text(encoding="utf-8")
    if text != expected:
        diff = "".join(difflib.unified_diff(
            expected.splitlines(keepends=True), text.splitlines(keepends=True),
            fromfile=f"tests/golden/{name}", tofile="actual"))
        pytest.fail(f"output differs from tests/golden/{name}:\n{diff}", pytrace=False)


def assert_distinct_mistakes(corpus: list[Path], at_least: int) -> None:
    """A bad-input corpus: at least ``at_least`` files, each stating its one mistake on its
    first line (``# mistake: ...``), no two the same mistake."""
    mistakes = [p.read_text(encoding="utf-8").splitlines()[0] for p in corpus]
    assert len(corpus) >= at_least
    assert all(line.startswith("# mistake: ") for line in mistakes)
    assert len(set(mistakes)) == len(mistakes)
