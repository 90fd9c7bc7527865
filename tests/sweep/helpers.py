"""Shared by the sweep tests: the shipped task, a task whose verdict lies, reading a sweep."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from snapfit.sweep.job import TIMING_FIELDS
from tests.paths import beside_task_models

ROOT = Path(__file__).resolve().parents[2]
ESTOP_TASK = ROOT / "tasks" / "estop_button.task"
APPROACH_EXIT = "-> fast_z_search"


def lying_task(folder: Path) -> Path:
    """The e-stop task declaring success right after the approach: every run reports
    SUCCESS with the switch in the air, so every verdict disagrees with the truth. (It
    stays a lie whatever the snap detector becomes, unlike a wedging push.)"""
    text = ESTOP_TASK.read_text(encoding="utf-8")
    assert text.count(APPROACH_EXIT) == 1
    path = beside_task_models(folder) / "lying.task"
    path.write_text(text.replace(APPROACH_EXIT, "-> done"), encoding="utf-8")
    return path


APPROACH_UNTIL = "until abs(error(y)) < 0.3 mm"


def slow_task(folder: Path) -> Path:
    """The e-stop task holding its approach for 110 s (its exit never true, its timeout
    110 s): every run goes on for a long time, for a test that interrupts runs in progress."""
    text = ESTOP_TASK.read_text(encoding="utf-8")
    assert text.count(APPROACH_UNTIL) == 1 and text.count("timeout 4 s -> failed") >= 1
    text = text.replace(APPROACH_UNTIL, "until abs(error(y)) < -1 mm")
    text = text.replace("timeout 4 s -> failed", "timeout 110 s -> failed", 1)
    path = beside_task_models(folder) / "slow.task"
    path.write_text(text, encoding="utf-8")
    return path


def only_folder(parent: Path) -> Path:
    """The one sweep folder a command made under ``parent``."""
    found = [p for p in parent.iterdir() if p.is_dir()]
    assert len(found) == 1, found
    return found[0]


def report_of(folder: Path) -> dict[str, Any]:
    data: dict[str, Any] = json.loads((folder / "report.json").read_text(encoding="utf-8"))
    return data


def untimed(row: dict[str, Any]) -> dict[str, Any]:
    """A row or summary without the fields that measure the machine."""
    return {k: v for k, v in row.items() if k not in TIMING_FIELDS}
