"""Reading the JSON files snapfit is given back (models, snapshots, sweep summaries,
dataset lines): the one place that bounds what such a JSON file may be (its size limit,
:data:`MAX_JSON_BYTES`; the checks of :mod:`dsl.bounded_files`); and :func:`finite`,
which keeps NaN out of the JSON snapfit prints.

A JSON file a user points snapfit at may be anything: a FIFO or ``/dev/zero`` (a read that
never ends), bytes that are not UTF-8, arrays nested 100,000 deep (Python's decoder
recurses once per level), an integer of 5,000 digits (Python refuses to convert it). Each
is a :class:`JsonFileError` here, a ``ValueError`` whose message says what is wrong in
words, so every reader refuses it as it refuses a file that is not JSON at all. And a
document that parsed may still hold ``NaN`` or ``Infinity`` (Python's reader takes them):
:func:`non_finite` names the first, for the model readers that refuse them.

:func:`file_bytes` is the check of what such a file may be (a regular file, at most
:data:`MAX_JSON_BYTES`: :mod:`dsl.bounded_files`'s check, on the open descriptor);
:func:`read_file` words every refusal of reading a file (:mod:`dsl.bounded_files`'s words,
as a :class:`JsonFileError`) as every reader of a JSON file gives it (the models, a
sweep's manifest and run summaries, the files ``compare`` and ``learn`` read from a sweep,
the peg dataset's JSON lines), through
:func:`read_json_file` (one document) and :func:`read_json_lines` (one a line, a bad line a
:class:`JsonLineError` with its number); each reader wraps those words, with the path, in
its own error.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from dsl import bounded_files
from dsl.bounded_files import OsRefusedFileError, RefusedFileError, regular_bytes

MAX_JSON_BYTES = 256 * 1024 * 1024
"""The largest JSON file read [bytes] (a sweep summary with its trace is a few MB)."""
_KIND = "a JSON file"
"""A JSON file as the message of one too large names it."""


class JsonFileError(ValueError):
    """A JSON file or text that cannot be read; the message says why, without the path."""


class UnreadableFileError(JsonFileError):
    """:func:`read_json_file`'s refusal of a file whose bytes were never read (not there, a
    folder, an OS error such as no permission): unlike a file that is not JSON, what it
    holds is unknown, so a reader that would keep a damaged file aside leaves it alone."""


class JsonLineError(JsonFileError):
    """A line of a JSON-lines file (:func:`read_json_lines`) that is not UTF-8 or not JSON:
    ``line``, its number (from 1); ``reason``, what is wrong with it in words, without the
    path or the line (the message is ``line 3: not JSON (...)``), so a reader names the
    place as it names places (``FILE:3``)."""

    def __init__(self, line: int, reason: str) -> None:
        super().__init__(f"line {line}: {reason}")
        self.line = line
        self.reason = reason


def file_bytes(path: Path | str) -> bytes:
    """The bytes of the regular file ``path``: :func:`dsl.bounded_files.regular_bytes` within
    :data:`MAX_JSON_BYTES` (checked on the open descriptor: a pipe is refused, never waited
    on). ``OSError`` if it cannot be read (``IsADirectoryError`` for a folder),
    :class:`JsonFileError` if it is no regular file or more than :data:`MAX_JSON_BYTES`."""
    try:
        return regular_bytes(path, MAX_JSON_BYTES, _KIND)
    except RefusedFileError as e:
        raise JsonFileError(str(e)) from None


def read_json(path: Path | str) -> Any:
    """The JSON document in the regular file ``path``; ``OSError`` if it cannot be opened,
    :class:`JsonFileError` if it is no regular file, too large, not UTF-8 or not JSON."""
    return parse_json(file_bytes(path))


def read_file(path: Path | str, what: str, missing: str = "") -> bytes:
    """The bytes of ``path`` within :data:`MAX_JSON_BYTES`, every refusal a
    :class:`JsonFileError` in :func:`dsl.bounded_files.read_file`'s words (``a folder, not a
    snap model``, ``cannot read the snap model (No such file or directory)`` or ``missing``
    if given, ``not a regular file (...)``): the one wording of a file that cannot be read,
    for :func:`read_json_file` and :func:`read_json_lines`. The OS's refusals are an
    :class:`UnreadableFileError`.
    """
    try:
        return bounded_files.read_file(path, what, MAX_JSON_BYTES, _KIND, missing)
    except OsRefusedFileError as e:
        raise UnreadableFileError(str(e)) from None
    except RefusedFileError as e:
        raise JsonFileError(str(e)) from None


def read_json_file(path: Path | str, what: str, missing: str = "") -> Any:
    """The JSON document in ``path``, every refusal a :class:`JsonFileError` whose message
    is the reason in words, without the path: :func:`read_file`'s for a file that cannot
    be read (``a folder, not a snap model``), :func:`parse_json`'s for one that is not
    UTF-8 or not JSON (``not JSON (Expecting value: line 1 column 1 (char 0))``)."""
    return parse_json(read_file(path, what, missing))


def read_json_lines(path: Path | str, what: str, missing: str = "") -> list[tuple[int, Any]]:
    """The JSON document on each line of ``path`` (JSON lines: one document a line, lines
    ended by ``\\n``; a blank line is skipped), with its line number (from 1).

    A file that cannot be read is refused as :func:`read_json_file` refuses it
    (:func:`read_file`: a folder, a pipe, a file too large, the OS's errors); a line that is
    not UTF-8 or not JSON is a :class:`JsonLineError` naming the line. Only ``\\n`` ends a
    line: ``str.splitlines`` would also split at a lone CR (JSON's whitespace) and at
    U+2028 or U+0085 (which may stand in a JSON string), and number the lines apart from
    the file's.
    """
    found: list[tuple[int, Any]] = []
    for number, raw in enumerate(read_file(path, what, missing).split(b"\n"), start=1):
        try:
            text = raw.decode("utf-8")
            if not text.strip():
                continue
            found.append((number, json.loads(text)))
        except json.JSONDecodeError as e:  # within one line: its column, not "line 1"
            raise JsonLineError(number, f"not JSON ({e.msg}, column {e.colno})") from None
        except (ValueError, RecursionError) as e:
            raise JsonLineError(number, str(refusal(e))) from None
    return found


def parse_json(text: str | bytes) -> Any:
    """``json.loads`` of ``text`` (UTF-8 when bytes), every refusal a JsonFileError."""
    try:
        if isinstance(text, bytes):
            text = text.decode("utf-8")
        return json.loads(text)
    except (ValueError, RecursionError) as e:
        raise refusal(e) from None


def refusal(error: ValueError | RecursionError) -> JsonFileError:
    """What ``json.loads`` (or the UTF-8 decode before it) raised, in words."""
    if isinstance(error, UnicodeDecodeError):
        return JsonFileError(f"not UTF-8 text (byte 0x{error.object[error.start]:02x} at "
                             f"{error.start})")
    if isinstance(error, RecursionError):
        return JsonFileError("not JSON a reader can take: nested too deeply")
    if isinstance(error, json.JSONDecodeError):
        return JsonFileError(f"not JSON ({error})")
    return JsonFileError(f"not JSON a reader can take ({error})")  # 4,300 digits and more


def non_finite(data: Any) -> str | None:
    """``key.path: NaN is not a finite number`` for the first NaN or infinite number in the
    JSON ``data`` (``json.loads`` takes ``NaN``, ``Infinity`` and ``1e999``), else None.
    The key path joins keys and list indices with dots (``sigma.2.5``), as pydantic's
    locations do; the walk is a loop, so any depth the reader took is walked."""
    todo: list[tuple[str, Any]] = [("", data)]
    while todo:
        path, value = todo.pop()
        if isinstance(value, float) and not math.isfinite(value):
            return f"{path or '(the document)'}: {json.dumps(value)} is not a finite number"
        items = (value.items() if isinstance(value, dict) else
                 enumerate(value) if isinstance(value, list) else ())
        todo.extend(reversed([(f"{path}.{k}" if path else str(k), v) for k, v in items]))
    return None


def finite(data: Any) -> Any:
    """``data`` with every NaN or infinite float made None (JSON's null): json.dumps would
    write ``NaN``, which is no JSON (a median of no successful runs is NaN)."""
    if isinstance(data, float):
        return data if math.isfinite(data) else None
    if isinstance(data, dict):
        return {k: finite(v) for k, v in data.items()}
    if isinstance(data, list | tuple):
        return [finite(v) for v in data]
    return data


__all__ = ["MAX_JSON_BYTES", "JsonFileError", "JsonLineError", "UnreadableFileError",
           "file_bytes", "finite", "non_finite", "parse_json", "read_file", "read_json",
           "read_json_file", "read_json_lines", "refusal"]
