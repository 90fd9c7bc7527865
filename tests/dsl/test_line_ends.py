"""Line ends of task files: CR alone (old Mac) reads as LF does, in both syntaxes."""

from __future__ import annotations

from pathlib import Path

import dsl


def test_a_task_file_with_old_mac_line_ends_reads_as_with_newlines(tmp_path: Path) -> None:
    """CR alone ends a line: the .task grammar read such a file as one line and called it
    empty; YAML read it already. Both give the model of the shipped file."""
    for suffix in (".task", ".yaml"):
        shipped = Path(__file__).parents[2] / "tasks" / f"estop_button{suffix}"
        path = tmp_path / f"cr{suffix}"
        path.write_bytes(shipped.read_bytes().replace(b"\n", b"\r"))
        assert dsl.to_json(dsl.load(path)) == dsl.to_json(dsl.load(shipped))
