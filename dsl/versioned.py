"""Versioned JSON files (learned models, snapshots): the one check of their format and version.

Every data file snapfit writes for itself to read back carries ``"format"`` (what it is) and
``"version"`` (of its layout). A file of another format or version is refused with the same
words wherever it is read; the caller wraps the reason in its own error (the file's path and
the error class that says which kind of file failed). The version must be the number
itself: ``true`` (which Python takes as 1) is refused.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from dsl.errors import SnapfitError
from dsl.json_files import JsonFileError, read_json_file


class VersionedFileError(SnapfitError):
    """``reason``: why the file cannot be used, in words, without its path."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


def is_version(got: object, version: int) -> bool:
    """Whether a file's ``"version"`` value ``got`` is ``version``: the number itself
    (JSON's true is Python's True, and True == 1: a boolean is no version number). Every
    reader of a versioned file asks this, its own message around it."""
    return not isinstance(got, bool) and got == version


def check_versioned(data: object, fmt: str, version: int, what: str,
                    remake: str = "") -> dict[str, Any]:
    """``data`` as a dict if it is a ``fmt`` document of ``version``; else VersionedFileError.

    ``what``: the kind of file with its article ("a snap model"); ``remake``: the command that
    makes a current one, named in the version message.
    """
    if not isinstance(data, dict) or data.get("format") != fmt:
        raise VersionedFileError(f"not {what} (format must be {fmt!r})")
    got = data.get("version")
    if not is_version(got, version):
        hint = f": remake it with `{remake}`" if remake else ""
        raise VersionedFileError(f"{what.split(' ', 1)[-1]} version {json.dumps(got)} is "
                                 f"not supported (this snapfit reads version {version}){hint}")
    return data


def read_versioned(path: Path | str, fmt: str, version: int, what: str,
                   remake: str = "") -> dict[str, Any]:
    """Read and check a versioned JSON file (see :func:`check_versioned`); a file that
    cannot be read is refused in :func:`dsl.json_files.read_json_file`'s words."""
    try:
        data = read_json_file(path, what)
    except JsonFileError as e:
        raise VersionedFileError(str(e)) from None
    return check_versioned(data, fmt, version, what, remake)
