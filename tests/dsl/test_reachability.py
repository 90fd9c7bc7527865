"""check's warnings for states and final states that no exit leads to (dsl.exit_checks):
what each costs the run, with a hint; and no shipped task has any load warning. The
rendered text is pinned by the corpus goldens (tests/bad_tasks/warn_unreachable_*)."""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from tests.paths import TASKS

SHIPPED = sorted([*TASKS.glob("*.task"), *TASKS.glob("*.yaml")])
BASE = (Path(__file__).resolve().parents[1] / "bad_tasks"
        / "warn_unreachable_success.yaml").read_text(encoding="utf-8")


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_no_shipped_task_warns(path: Path) -> None:
    assert dsl.load_file_with_warnings(path)[1] == []


def _warnings(text: str) -> dict[str, str]:
    return {w.key_path: w.message for w in dsl.load_with_warnings(text, "t.yaml")[1]}


def test_an_unreached_success_state_says_the_task_can_never_succeed() -> None:
    assert _warnings(BASE)["final.done"].endswith("so the task can never succeed")


def test_an_unreached_final_state_beside_a_reached_success_says_no_run_ends_there() -> None:
    """done reached again; a second success state 'also' and the failure one unreached."""
    text = BASE.replace('"Fz > 4 N -> failed"', '"Fz > 4 N -> done"')
    text = text.replace("final: {done: success, failed: failure}",
                        "final: {done: success, also: success, failed: failure, gone: failure}")
    found = _warnings(text)
    assert set(found) == {"final.also", "final.gone"}
    assert found["final.also"].endswith("so no run ends in it (success)")
    assert found["final.gone"].endswith("so no run ends in it (failure)")
