"""Reading the JSON files snapfit is given back (models, snapshots, sweep summaries,
dataset lines): the one place that bounds what such a file may be; and :func:`finite`,
which keeps NaN out of the JSON snapfit prints.

A JSON file a user points snapfit at may be anything: a FIFO or ``/dev/zero`` (a read that
never ends), bytes that are not UTF-8, arrays nested 100,000 deep (Python's decoder
recurses once per level), an integer of 5,000 digits (Python refuses to convert it). Each
is a :class:`JsonFileError` here, a ``ValueError`` whose message says what is wrong in
words, so every reader refuses it as it refuses a file that is not JSON at all. And a
document that parsed may still hold ``NaN`` or ``Infinity`` (Python's reader takes them):
:func:`non_finite` names the first, for the model readers that refuse them.

:func:`file_bytes` is the one check of what such a file may be (a regular file, at most
:data:`MAX_JSON_BYTES`), made before it is opened; :func:`read_file` is the one place that
words every refusal of reading a file (an OS error or a :class:`JsonFileError`) as every
reader of a JSON file gives it (the models, a sweep's manifest and run summaries, the files
``compare`` and ``learn`` read from a sweep, the peg dataset's JSON lines), through
:func:`read_json_file` (one document) and :func:`read_json_lines` (one a line, a bad line a
:class:`JsonLineError` with its number); each reader wraps those words, with the path, in
its own error.
"""

from __future__ import annotations

import json
import math
import stat
from pathlib import Path
from typing import Any

MAX_JSON_BYTES = 256 * 1024 * 1024
"""The largest JSON file read [bytes] (a sweep summary with its trace is a few MB)."""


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
    """The bytes of the regular file ``path``: the one check of what a JSON file (or a file
    of JSON lines) may be, made on the file's ``stat`` before it is opened (a FIFO would
    block the open itself). ``OSError`` if it cannot be read (``IsADirectoryError`` for a
    folder), :class:`JsonFileError` if it is no regular file or more than
    :data:`MAX_JSON_BYTES`."""
    p = Path(path)
    info = p.stat()
    if stat.S_ISDIR(info.st_mode):
        raise IsADirectoryError(21, "Is a directory", str(p))
    if not stat.S_ISREG(info.st_mode):
        raise JsonFileError("not a regular file (a pipe or a device is never read)")
    if info.st_size > MAX_JSON_BYTES:
        raise JsonFileError(f"{info.st_size:,} bytes, more than the {MAX_JSON_BYTES:,} a "
                            "JSON file may have")
    return p.read_bytes()


def read_json(path: Path | str) -> Any:
    """The JSON document in the regular file ``path``; ``OSError`` if it cannot be opened,
    :class:`JsonFileError` if it is no regular file, too large, not UTF-8 or not JSON."""
    return parse_json(file_bytes(path))


def read_file(path: Path | str, what: str, missing: str = "") -> bytes:
    """The bytes of ``path`` (:func:`file_bytes`), every refusal a :class:`JsonFileError`
    whose message is the reason in words, without the path: the one wording of a file that
    cannot be read, for :func:`read_json_file` and :func:`read_json_lines`.

    ``what``: the file as a message names it, with its article (``"a snap model"``). A
    folder is ``a folder, not a snap model``; a file that is not there ``missing`` if
    given, else, as every other OS error, ``cannot read the snap model (No such file or
    directory)``; a file that is no regular file or too large keeps :func:`file_bytes`'s
    words. The OS's refusals are an :class:`UnreadableFileError`.
    """
    try:
        return file_bytes(path)
    except IsADirectoryError:
        raise UnreadableFileError(f"a folder, not {what}") from None
    except FileNotFoundError as e:
        raise UnreadableFileError(missing or _os_words(e, what)) from None
    except OSError as e:
        raise UnreadableFileError(_os_words(e, what)) from None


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


def _os_words(error: OSError, what: str) -> str:
    """``cannot read the snap model (Permission denied)``: the OS's reason, not its errno
    and path (the caller's message names the path)."""
    return f"cannot read the {what.split(' ', 1)[-1]} ({error.strerror or error})"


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
