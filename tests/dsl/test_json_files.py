"""dsl.json_files: every JSON file a user points snapfit at is read within bounds, and a
file that is no regular file, not UTF-8, nested too deeply or holding a 5,000-digit integer
is a JsonFileError (a ValueError with the reason in words), never a hang or another
exception; the readers built on it refuse such files as bad input."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

import dsl
import dsl.json_files
from dsl.errors import TaskFileError
from dsl.file_paths import beside_task, expanded
from dsl.json_files import (
    JsonFileError,
    JsonLineError,
    UnreadableFileError,
    non_finite,
    parse_json,
    read_json,
    read_json_file,
    read_json_lines,
)
from dsl.observation_model import ObservationModelError
from dsl.observation_model import load as load_observation_model
from learn.approach import load_profiles
from learn.snap_model import ModelError, SnapModel
from tests.no_hang import within


@pytest.mark.parametrize(("content", "says"), [
    (b"\xff\xfe{}", "not UTF-8 text (byte 0xff at 0)"),
    (b"[" * 100_000 + b"]" * 100_000, "nested too deeply"),
    (b'{"n": ' + b"9" * 5000 + b"}", "not JSON a reader can take (Exceeds the limit"),
    (b"{", "not JSON (Expecting property name"),
])
def test_a_bad_json_file_is_a_json_file_error(content: bytes, says: str,
                                              tmp_path: Path) -> None:
    path = tmp_path / "m.json"
    path.write_bytes(content)
    with pytest.raises(JsonFileError) as info:
        read_json(path)
    assert says in str(info.value)
    assert isinstance(info.value, ValueError)  # what the readers catch


def test_a_pipe_or_a_device_is_never_read(tmp_path: Path) -> None:
    """A FIFO would block the read for ever, /dev/zero would fill the memory."""
    fifo = tmp_path / "m.json"
    os.mkfifo(fifo)
    for path in (fifo, Path("/dev/zero")):
        with within(10), pytest.raises(JsonFileError, match="not a regular file"):
            read_json(path)
    with pytest.raises(IsADirectoryError):
        read_json(tmp_path)


def test_good_json_reads() -> None:
    assert parse_json(b'{"a": [1, 2.5]}') == {"a": [1, 2.5]}


def test_a_snap_model_that_is_not_utf8_is_a_model_error(tmp_path: Path) -> None:
    """It was a UnicodeDecodeError past the reader: exit 3 for bad input."""
    path = tmp_path / "snap.json"
    path.write_bytes(b"\xff\xfe\x00{")
    with pytest.raises(ModelError, match="not UTF-8 text"):
        SnapModel.load(path)


def test_a_task_file_that_is_a_pipe_is_refused_not_read(tmp_path: Path) -> None:
    fifo = tmp_path / "t.task"
    os.mkfifo(fifo)
    with pytest.raises(TaskFileError) as info:
        dsl.load(fifo)
    assert "not a regular file" in info.value.first.message


def test_an_unknown_home_is_left_as_written() -> None:
    """~nosuchuser: expanduser raises RuntimeError; the path is then simply not found."""
    assert expanded("~nosuchuser_snapfit/x.json") == Path("~nosuchuser_snapfit/x.json")
    assert expanded("models/x.json") == Path("models/x.json")


def test_a_path_beside_the_task_is_absolute_and_normalised(tmp_path: Path) -> None:
    """A relative model path is taken from the task file's folder, ``..`` folded away, so
    an error's "the file is ..." shows the path read (it showed ``sub/../models``)."""
    task = str(tmp_path / "sub" / "t.task")
    assert beside_task("../models/snap.json", task) == tmp_path / "models" / "snap.json"
    assert beside_task("/abs/./m.json", task) == Path("/abs/m.json")
    assert beside_task("m.json", None) == Path.cwd() / "m.json"


@pytest.mark.parametrize(("text", "says"), [
    ('{"mu": [1, 2, NaN]}', "mu.2: NaN is not a finite number"),
    ('{"a": {"b": [[0], [1e999]]}}', "a.b.1.0: Infinity is not a finite number"),
    ('{"a": -Infinity, "b": NaN}', "a: -Infinity is not a finite number"),
    ('[' * 900 + 'NaN' + ']' * 900, "NaN is not a finite number"),
])
def test_non_finite_names_the_first_nan_or_infinity_by_its_key_path(text: str,
                                                                    says: str) -> None:
    """Python's JSON reader takes NaN, Infinity and 1e999 (inf); the model readers refuse
    them by the key path this gives (the walk is a loop: any depth the reader took)."""
    got = non_finite(parse_json(text))
    assert got is not None and got.endswith(says), got
    assert non_finite(parse_json('{"a": [1, 2.5, {"b": true, "c": null}]}')) is None


def _unreadable(tmp_path: Path, kind: str) -> Path:
    """A file that is not there, a folder, or a file that is no JSON."""
    path = tmp_path / kind / "m.json"
    path.parent.mkdir()
    if kind == "folder":
        path.mkdir()
    elif kind == "not JSON":
        path.write_text("{", encoding="utf-8")
    return path


@pytest.mark.parametrize(("kind", "says"), [
    ("missing", "cannot read the snap model (No such file or directory)"),
    ("folder", "a folder, not a snap model"),
    ("not JSON", "not JSON (Expecting property name enclosed in double quotes: line 1 "
                 "column 2 (char 1))"),
])
def test_a_file_that_cannot_be_read_is_refused_in_words(tmp_path: Path, kind: str,
                                                        says: str) -> None:
    """The OS's reason without its errno and the path (the caller's message has the path)."""
    with pytest.raises(JsonFileError) as info:
        read_json_file(_unreadable(tmp_path, kind), "a snap model")
    assert str(info.value) == says
    # The OS refused: what the file holds is unknown (a sweep leaves it, it keeps a file
    # that is no JSON aside as damaged).
    assert isinstance(info.value, UnreadableFileError) == (kind != "not JSON")
    with pytest.raises(UnreadableFileError, match=r"^no such file: make it$"):
        read_json_file(tmp_path / "none.json", "a snap model", missing="no such file: make it")


@pytest.mark.parametrize("kind", ["missing", "folder", "not JSON"])
def test_every_model_reader_refuses_an_unreadable_file_in_the_same_words(
        tmp_path: Path, kind: str) -> None:
    """The snap model, the approach profile and the observation model say what
    read_json_file says of the file (the observation model said "cannot be read", the
    approach model "[Errno 2] No such file or directory: '<the path again>'")."""
    path = _unreadable(tmp_path, kind)
    readers = [("a snap model", SnapModel.load, ModelError),
               ("an approach model", load_profiles, ModelError),
               ("an observation model", load_observation_model, ObservationModelError)]
    for what, read, error in readers:
        with pytest.raises(JsonFileError) as words:
            read_json_file(path, what)
        with pytest.raises(error) as info:
            read(path)
        assert info.value.path == str(path)
        assert info.value.reason == str(words.value), what


def test_json_lines_refuse_a_file_as_a_json_file_is_refused(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """read_json_lines's file checks are read_json_file's, in its words: a pipe (refused
    before it is opened, or the open would block for ever), a file larger than
    MAX_JSON_BYTES, a folder, a file not there."""
    fifo = tmp_path / "d.jsonl"
    os.mkfifo(fifo)
    big = tmp_path / "big.jsonl"
    big.write_text('{"a": 1}\n' * 4)
    monkeypatch.setattr(dsl.json_files, "MAX_JSON_BYTES", 20)
    cases = [(fifo, "not a regular file (a pipe or a device is never read)"),
             (big, "36 bytes, more than the 20 a JSON file may have"),
             (tmp_path, "a folder, not a peg dataset"),
             (tmp_path / "none.jsonl", "cannot read the peg dataset (No such file or directory)")]
    for path, says in cases:
        with within(10), pytest.raises(JsonFileError) as lines:
            read_json_lines(path, "a peg dataset")
        with within(10), pytest.raises(JsonFileError) as whole:
            read_json_file(path, "a peg dataset")
        assert str(lines.value) == str(whole.value) == says
        assert type(lines.value) is type(whole.value)
    with pytest.raises(UnreadableFileError, match=r"^make it first$"):
        read_json_lines(tmp_path / "none.jsonl", "a peg dataset", missing="make it first")


@pytest.mark.parametrize(("content", "line", "says"), [
    (b'{"a": 1}\n\n{"b": \n', 3, "not JSON (Expecting value, column 7)"),
    (b'{"a": 1}\n[1]\n{"b": 2}\n\xff{}\n', 4, "not UTF-8 text (byte 0xff at 0)"),
    (b'{"a": 1}\n' + b"[" * 100_000 + b"]" * 100_000, 2,
     "not JSON a reader can take: nested too deeply"),
])
def test_a_bad_json_line_is_named_by_its_number(content: bytes, line: int, says: str,
                                                tmp_path: Path) -> None:
    path = tmp_path / "d.jsonl"
    path.write_bytes(content)
    with pytest.raises(JsonLineError) as info:
        read_json_lines(path, "a peg dataset")
    assert (info.value.line, info.value.reason) == (line, says)
    assert str(info.value) == f"line {line}: {says}"


def test_json_lines_are_ended_by_a_newline_only(tmp_path: Path) -> None:
    """Blank lines are skipped but counted; a CR is whitespace, before the newline or
    between two tokens; U+2028 or U+0085 in a string does not end the line (str.splitlines
    split there, and at a lone CR, and numbered every later line wrong)."""
    path = tmp_path / "d.jsonl"
    path.write_bytes('{"a": "x\u2028y\x85z"}\r\n\n  \n{"b":\r2}\n'.encode())
    assert read_json_lines(path, "a peg dataset") == [(1, {"a": "x\u2028y\x85z"}),
                                                      (4, {"b": 2})]
