"""assembly-run check --strict: warnings become errors (exit 2); without it they do not."""

from __future__ import annotations

from pathlib import Path

import pytest

from snapfit.cli import main

ROOT = Path(__file__).resolve().parents[2]
WARN = sorted((ROOT / "tests" / "bad_tasks").glob("warn_*.yaml"))


@pytest.mark.parametrize("path", WARN, ids=lambda p: p.stem)
def test_warning_files_fail_only_under_strict(path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    """A warn_* file: exit 0 without --strict, exit 2 with it, the warning on stderr."""
    assert main(["check", str(path)]) == 0
    capsys.readouterr()
    assert main(["check", "--strict", str(path)]) == 2
    err = capsys.readouterr().err
    assert "warning:" in err and "treated as errors (--strict)" in err


def test_a_clean_task_passes_strict(capsys: pytest.CaptureFixture[str]) -> None:
    """The shipped task has no warning: --strict exits 0 and prints the summary."""
    assert main(["check", "--strict", str(ROOT / "tasks" / "estop_button.yaml")]) == 0
    assert ": ok: task 'estop_button'" in capsys.readouterr().out


def test_strict_still_reports_errors_as_errors() -> None:
    """A file with errors exits 2 with or without --strict."""
    bad = str(ROOT / "tests" / "bad_tasks" / "unknown_key.yaml")
    assert main(["check", bad]) == 2
    assert main(["check", "--strict", bad]) == 2


SHIPPED = sorted([*(ROOT / "tasks").glob("*.task"), *(ROOT / "tasks").glob("*.yaml")])


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_task_passes_strict(path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    """What we ship gives no warning, the checks that need the scene and the solver
    included (the UR cell's fast search was capped by the impact check at 40 mm/s)."""
    assert main(["check", "--strict", str(path)]) == 0, capsys.readouterr().err
