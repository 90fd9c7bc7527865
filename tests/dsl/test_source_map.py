"""The source map is kept with the loaded task (Task.source_map), in both syntaxes, and
dsl.relocate places a diagnostic found after the load with it, without parsing the file
again: a file this process has not loaded keeps the positions given."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

import dsl
from dsl.errors import Diagnostic, SourcePos
from dsl.relocate import relocated
from tests.paths import TASKS

# The ft_sensor site's name in each shipped file: (line, column) of its value.
WHERE = {"task": "ft_sensor ft_sensor", "yaml": "ft_sensor: ft_sensor"}


def _value_pos(path: Path, syntax: str) -> tuple[int, int]:
    lines = path.read_text(encoding="utf-8").splitlines()
    line = next(i for i, t in enumerate(lines) if WHERE[syntax] in t)
    return line + 1, lines[line].index(WHERE[syntax]) + len(WHERE[syntax]) - 8


@pytest.mark.parametrize("syntax", ["task", "yaml"])
def test_a_loaded_task_keeps_where_each_key_is_written(syntax: str) -> None:
    path = TASKS / f"estop_button.{syntax}"
    source = dsl.load(path).source_map
    assert source is not None
    pos = source.find("robot.ft_sensor")
    assert pos is not None and (pos.line, pos.col) == _value_pos(path, syntax)


def test_the_map_is_no_part_of_the_task() -> None:
    """The two syntaxes' maps differ; the tasks are still equal, and a copy keeps it."""
    a, b = dsl.load(TASKS / "estop_button.task"), dsl.load(TASKS / "estop_button.yaml")
    assert a.source_map != b.source_map and a == b
    assert a.model_copy().source_map is a.source_map


@pytest.mark.parametrize("syntax", ["task", "yaml"])
def test_relocated_places_a_later_problem_with_the_loaded_map(syntax: str,
                                                               tmp_path: Path) -> None:
    path = tmp_path / f"t.{syntax}"
    shutil.copy(TASKS / f"estop_button.{syntax}", path)
    late = Diagnostic("unknown site", SourcePos(str(path), 1, 1), "robot.ft_sensor")
    # Not loaded in this process: the file is not parsed, the position given is kept.
    assert [d.pos for d in relocated([late], path)] == [late.pos]
    dsl.load(path)
    (moved,) = relocated([late], path)
    assert moved.pos is not None and (moved.pos.line, moved.pos.col) == _value_pos(path, syntax)
    assert WHERE[syntax] in moved.source_line
