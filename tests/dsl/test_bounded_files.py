"""dsl.bounded_files: a file is checked on the descriptor it was opened as, and the open
never waits, so a file swapped for a pipe (or a larger file) after its stat is refused in
the words of one that was a pipe all along, never waited on for ever."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from dsl import bounded_files
from dsl.bounded_files import OsRefusedFileError, RefusedFileError, read_file, regular_bytes
from dsl.json_files import JsonFileError, UnreadableFileError, read_json_file
from tests.no_hang import within


def _swap_after_stat(monkeypatch: pytest.MonkeyPatch, path: Path,
                     swap: Callable[[Path], None]) -> None:
    """Make the race deterministic: the first stat of ``path`` sees the file it is, then
    ``swap`` replaces it before the open."""
    real = os.stat
    done: list[bool] = []

    def stat_then_swap(target: Any, *args: Any, **kwargs: Any) -> os.stat_result:
        info = real(target, *args, **kwargs)
        if not done and os.fspath(target) == str(path):
            done.append(True)
            swap(path)
        return info

    monkeypatch.setattr(bounded_files.os, "stat", stat_then_swap)


def _fifo(path: Path) -> None:
    path.unlink()
    os.mkfifo(path)


def test_a_file_swapped_for_a_pipe_after_its_stat_is_refused_not_waited_on(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The stat said a small regular file; the open found a FIFO (with no writer: a
    blocking open waits for ever). O_NONBLOCK opens it at once, fstat refuses it."""
    path = tmp_path / "m.json"
    path.write_text("{}")
    _swap_after_stat(monkeypatch, path, _fifo)
    with within(10), pytest.raises(JsonFileError) as info:
        read_json_file(path, "a snap model")
    assert str(info.value) == "not a regular file (a pipe or a device is never read)"
    assert not isinstance(info.value, UnreadableFileError)  # as a pipe stated as one is
    assert path.is_fifo()


@pytest.mark.parametrize(("swap", "says", "os_refused"), [
    (lambda p: p.write_text("x" * 30), "30 bytes, more than the 20 a trace may have", False),
    (lambda p: (p.unlink(), p.mkdir()), "a folder, not a trace", True),
    (_fifo, "not a regular file (a pipe or a device is never read)", False),
])
def test_what_was_opened_is_what_is_checked(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                            swap: Callable[[Path], None], says: str,
                                            os_refused: bool) -> None:
    """A file that grew past the limit, or became a folder or a pipe, between its stat and
    its open is refused as one that was so when stated."""
    path = tmp_path / "trace.csv"
    path.write_text("x")
    _swap_after_stat(monkeypatch, path, swap)
    with within(10), pytest.raises(RefusedFileError) as info:
        read_file(path, "a trace", 20, "a trace")
    assert str(info.value) == says
    assert isinstance(info.value, OsRefusedFileError) == os_refused


def test_a_regular_file_reads_whole_and_blocking(tmp_path: Path) -> None:
    """O_NONBLOCK is cleared once the descriptor is known to be a regular file's."""
    path = tmp_path / "m.json"
    path.write_bytes(b"a,b\n1,2\n")
    assert regular_bytes(path, 8, "a trace") == b"a,b\n1,2\n"
    with pytest.raises(RefusedFileError, match=r"^8 bytes, more than the 7 a trace may have$"):
        regular_bytes(path, 7, "a trace")
    for device in (Path("/dev/zero"), Path("/dev/null")):
        with within(10), pytest.raises(RefusedFileError, match="not a regular file"):
            regular_bytes(device, 8, "a trace")


def test_a_task_file_swapped_for_a_pipe_after_its_stat_is_refused_not_waited_on(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """dsl.load reads a task file through the same checks (it had its own stat, then a
    blocking read of whatever the path was by then): a pipe is a task-file error."""
    import dsl
    from dsl.errors import TaskFileError

    path = tmp_path / "t.task"
    path.write_text("task t\n")
    _swap_after_stat(monkeypatch, path, _fifo)
    with within(10), pytest.raises(TaskFileError) as info:
        dsl.load(path)
    assert info.value.first.message == (f"cannot read the task file {path}: not a regular "
                                        "file (a pipe or a device is never read)")
    assert path.is_fifo()
