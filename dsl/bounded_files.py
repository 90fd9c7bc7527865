"""Reading a file a user points snapfit at, within bounds: the one check of what such a file
may be (a regular file of at most a limit of bytes, the limit the reader's) and the one
wording of a file that cannot be read, for every reader of one (the JSON files of
:mod:`dsl.json_files`, the trace CSV of :mod:`dsl.trace_csv`).

Such a file may be anything: a FIFO (an open for reading waits for a writer that may never
come), a device (``/dev/zero``: a read that never ends), a folder, a file of gigabytes. The
check is made on the open descriptor (``fstat``) and the open itself never waits
(``O_NONBLOCK``), so a file swapped for a pipe between a ``stat`` and the open is refused,
not waited on. The same check is made on a ``stat`` before the open too: a pipe or a device
is then not even opened (opening some devices acts: a serial line, a tape drive).
"""

from __future__ import annotations

import errno
import math
import os
import stat
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import BinaryIO

_OPEN_FLAGS = os.O_RDONLY | os.O_NONBLOCK | os.O_NOCTTY | os.O_CLOEXEC
"""A read-only open that never waits (a FIFO without a writer) and never makes a terminal
the process's own."""


class RefusedFileError(ValueError):
    """A file that is not read; the message says why, in words, without the path."""


class OsRefusedFileError(RefusedFileError):
    """:func:`read_file`'s refusal of a file the OS would not give (not there, a folder, no
    permission): its bytes were never read, so what it holds is unknown."""


def _check(info: os.stat_result, path: str, limit: float, kind: str) -> None:
    """Refuse what ``info`` (a ``stat`` of ``path``) shows is no file to read: a folder
    (``IsADirectoryError``, as ``open`` says it), a pipe or a device, more than ``limit``
    bytes (:class:`RefusedFileError`, ``kind`` the file as the size message names it)."""
    if stat.S_ISDIR(info.st_mode):
        raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), path)
    if not stat.S_ISREG(info.st_mode):
        raise RefusedFileError("not a regular file (a pipe or a device is never read)")
    if info.st_size > limit:
        raise RefusedFileError(f"{info.st_size:,} bytes, more than the {limit:,} {kind} may "
                               "have")


@contextmanager
def opened_regular(path: Path | str, limit: float = math.inf,
                   kind: str = "a file") -> Iterator[BinaryIO]:
    """``path`` opened for reading in binary, if it is a regular file of at most ``limit``
    bytes: the checks of :func:`regular_bytes` (on a ``stat`` before the open and on the
    open descriptor after it), for a reader that reads the file its own way (a task file,
    whose refusal of a large one names the line where its limit is passed)."""
    name = os.fspath(path)
    _check(os.stat(name), name, limit, kind)
    fd = os.open(name, _OPEN_FLAGS)
    with open(fd, "rb", closefd=True) as f:
        _check(os.fstat(fd), name, limit, kind)
        os.set_blocking(fd, True)  # a regular file: reads never wait anyway
        yield f


def regular_bytes(path: Path | str, limit: int, kind: str) -> bytes:
    """The bytes of the regular file ``path``, at most ``limit`` of them: ``OSError`` if it
    cannot be opened (``IsADirectoryError`` for a folder), :class:`RefusedFileError` if it is
    no regular file or more than ``limit`` bytes (``kind``: the file as the message names
    it, ``a JSON file``). Checked on a ``stat`` before the open and on the open descriptor
    after it (the file opened may not be the file stated); a file that grew past the limit
    since is refused as one that was larger."""
    with opened_regular(path, limit, kind) as f:
        data = f.read(limit + 1)
        if len(data) > limit:
            _check(os.fstat(f.fileno()), os.fspath(path), limit, kind)
            raise RefusedFileError(f"more than the {limit:,} bytes {kind} may have")
    return data


def read_file(path: Path | str, what: str, limit: int, kind: str, missing: str = "") -> bytes:
    """The bytes of ``path`` (:func:`regular_bytes`), every refusal a
    :class:`RefusedFileError` whose message is the reason in words, without the path: the
    one wording of a file that cannot be read.

    ``what``: the file as a message names it, with its article (``"a snap model"``). A
    folder is ``a folder, not a snap model``; a file that is not there ``missing`` if
    given, else, as every other OS error, ``cannot read the snap model (No such file or
    directory)``; a file that is no regular file or too large keeps :func:`regular_bytes`'s
    words. The OS's refusals are an :class:`OsRefusedFileError`.
    """
    try:
        return regular_bytes(path, limit, kind)
    except IsADirectoryError:
        raise OsRefusedFileError(f"a folder, not {what}") from None
    except FileNotFoundError as e:
        raise OsRefusedFileError(missing or _os_words(e, what)) from None
    except OSError as e:
        raise OsRefusedFileError(_os_words(e, what)) from None


def _os_words(error: OSError, what: str) -> str:
    """``cannot read the snap model (Permission denied)``: the OS's reason, not its errno
    and path (the caller's message names the path)."""
    return f"cannot read the {what.split(' ', 1)[-1]} ({error.strerror or error})"


__all__ = ["OsRefusedFileError", "RefusedFileError", "opened_regular", "read_file",
           "regular_bytes"]
