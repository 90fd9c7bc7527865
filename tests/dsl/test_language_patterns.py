"""docs/language.md, "Setpoints that change, and search patterns": its YAML and .task
blocks are one state, which loads in each syntax into the same model; its table's rows
are what the writers write."""

from __future__ import annotations

import re
from pathlib import Path

import dsl
from dsl.text.writer import write_task
from dsl.yaml.writer import write_yaml

ROOT = Path(__file__).resolve().parents[2]
DOC = (ROOT / "docs" / "language.md").read_text(encoding="utf-8")
SECTION = DOC.split("\n### Setpoints that change, and search patterns\n", 1)[1].split(
    "\n### ", 1)[0]
BLOCKS = dict(re.findall(r"^```(yaml|task)\n(.*?)^```", SECTION, re.M | re.S))
BASE = (ROOT / "tests" / "bad_tasks" / "spiral_missing_radius.yaml").read_text(
    encoding="utf-8").split("\n  approach:\n")[0]
TASK_BASE = (ROOT / "tests" / "bad_tasks" / "spiral_on_angle_task.task").read_text(
    encoding="utf-8").split("state approach:")[0]


def _both() -> tuple[dsl.Task, dsl.Task]:
    yaml_text = BASE.replace("initial: approach", "initial: spiral_search") + "\n" + \
        BLOCKS["yaml"]
    task_text = TASK_BASE.replace("start approach", "start spiral_search") + BLOCKS["task"]
    return (dsl.load_text(yaml_text, "doc.yaml", "yaml"),
            dsl.load_text(task_text, "doc.task", "task"))


def test_the_two_blocks_are_one_state() -> None:
    """The YAML and .task blocks load (in a task around them) into equal models."""
    from_yaml, from_task = _both()
    assert dsl.to_json(from_yaml) == dsl.to_json(from_task)


def test_the_table_rows_are_what_the_writers_write() -> None:
    """Each cell of the patterns table is a line the writer of its syntax produces."""
    from_yaml, _ = _both()
    yaml_text, task_text = write_yaml(from_yaml), write_task(from_yaml)
    rows = re.findall(r"^\| (?:spiral|wiggle)[^|]*\| `([^`]*)` \| `([^`]*)` \|$", SECTION, re.M)
    assert len(rows) == 2
    for yaml_cell, task_cell in rows:
        assert yaml_cell in yaml_text
        assert task_cell in task_text


def test_the_stored_values_blocks_are_one_state() -> None:
    """docs/language.md, "Stored values": the YAML and .task blocks load into one model."""
    section = DOC.split("\n### Stored values\n", 1)[1].split("\n### ", 1)[0]
    blocks = dict(re.findall(r"^```(yaml|task)\n(.*?)^```", section, re.M | re.S))
    yaml_text = BASE.replace("initial: approach", "initial: y_search") + "\n" + blocks["yaml"]
    yaml_text = yaml_text.replace("y_contact", "done")
    task_text = TASK_BASE.replace("start approach", "start y_search") + blocks["task"]
    task_text = task_text.replace("y_contact", "done")
    from_yaml = dsl.load_text(yaml_text, "doc.yaml", "yaml")
    assert dsl.to_json(from_yaml) == dsl.to_json(dsl.load_text(task_text, "doc.task", "task"))
    assert from_yaml.states["y_search"].stores[0].when == "exit"
