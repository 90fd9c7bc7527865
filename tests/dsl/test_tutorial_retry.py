"""docs/tutorial.md, "7.5 Push again, up to 3 times, then fail": its YAML and .task blocks,
put in place of the shipped task's ``push``, load in each syntax to one model and run as
written: seed 0 succeeds; a push too weak for the latch retries and fails on the third."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

import dsl
from snapfit.api import run

ROOT = Path(__file__).resolve().parents[2]
DOC = (ROOT / "docs" / "tutorial.md").read_text(encoding="utf-8")
SECTION = DOC.split("\n## 7.5 Push again, up to 3 times, then fail\n", 1)[1].split("\n## ", 1)[0]
BLOCKS = dict(re.findall(r"^```(yaml|task)\n(.*?)^```", SECTION, re.M | re.S))


def _with_retry(syntax: str) -> str:
    """The shipped task of ``syntax`` with the section's block in place of ``push``."""
    text = (ROOT / "tasks" / f"estop_button.{syntax}").read_text(encoding="utf-8")
    if syntax == "task":
        start = text.index("state push ")
        end = text.index("# 7.5 keep pushing")
    else:
        start = text.index("  push:\n")
        end = text.index("  # 7.5 keep pushing")
    return text[:start] + BLOCKS[syntax] + "\n" + text[end:]


def _load(syntax: str, params: dict[str, str] | None = None) -> dsl.Task:
    # Named as a file beside the shipped task, so its snap model path reads the same.
    name = str(ROOT / "tasks" / f"retry.{syntax}")
    task, warnings = dsl.load_with_warnings(_with_retry(syntax), name, syntax,
                                            params=params)
    assert [w.render() for w in warnings] == []
    return task


def test_the_two_blocks_are_one_retry_loop() -> None:
    """Both syntaxes give the same model, with push -> back_off -> push bounded."""
    assert json.loads(dsl.to_json(_load("yaml"))) == json.loads(dsl.to_json(_load("task")))


def test_without_the_bound_check_warns_of_the_cycle() -> None:
    """Drop the entries(push) line: the cycle push -> back_off -> push is a warning."""
    text = _with_retry("task").replace(
        "    until time_in_state > 1.5 s and entries(push) >= 3 -> failed\n", "")
    _, warnings = dsl.load_with_warnings(text, "retry.task", "task")
    assert [w.message for w in warnings] == [
        "the states push -> back_off -> push form a cycle that nothing bounds: the machine "
        "may go round it until the episode limit"]
    assert warnings[0].hint == ("count the tries, e.g. 'until ... and entries(push) >= 3 -> "
                                "failed' in state 'push'")


@pytest.mark.parametrize("syntax", ["task", "yaml"])
def test_a_weak_push_retries_three_times_then_fails(syntax: str) -> None:
    """push_force 8 N does not pass the latch: three pushes, two back-offs, failed, and the
    truth agrees. The switch does sink to its seat depth, beside the hook, which it never
    deflects: the end pose alone looks latched, so the truth also asks for the snap clock's
    hook pass (sim.truth.SnapClock); without it this run was "snapped" and disagreed."""
    report = run(_load(syntax, {"push_force": "8 N"}), seed=0)
    names = [v.name for v in report.result.states]
    assert names[names.index("push"):] == ["push", "back_off", "push", "back_off", "push",
                                           "failed"]
    assert not report.success
    assert report.sim_truth["seated"] and report.sim_truth["snap_time_s"] is None
    assert not report.sim_truth["snapped"] and not report.sim_truth["goal_reached"]


def test_the_retry_task_succeeds_as_written() -> None:
    """Seed 0 with the shipped push force: it snaps, seats and passes the depth check."""
    report = run(_load("task"), seed=0)
    assert report.success, report.result.reason
