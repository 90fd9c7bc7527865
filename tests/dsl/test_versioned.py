"""dsl.versioned: the one check of a data file's format and version, in the same words for
every kind of file."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from dsl.versioned import VersionedFileError, check_versioned, read_versioned


def test_a_current_file_reads_back_as_written(tmp_path: Path) -> None:
    path = tmp_path / "m.json"
    path.write_text(json.dumps({"format": "f", "version": 3, "x": 1}), encoding="utf-8")
    assert read_versioned(path, "f", 3, "a thing")["x"] == 1


@pytest.mark.parametrize(("data", "reason"), [
    ([1, 2], "not a thing (format must be 'f')"),
    ({"format": "g", "version": 3}, "not a thing (format must be 'f')"),
    ({"format": "f", "version": 2},
     "thing version 2 is not supported (this snapfit reads version 3): remake it with `mk`"),
    # JSON's true is Python's True, which equals 1: it read as version 1.
    ({"format": "f", "version": True},
     "thing version true is not supported (this snapfit reads version 3): remake it with `mk`"),
    ({"format": "f"},
     "thing version null is not supported (this snapfit reads version 3): remake it with `mk`"),
])
def test_another_format_or_version_is_refused_in_words(data: object, reason: str) -> None:
    with pytest.raises(VersionedFileError) as e:
        check_versioned(data, "f", 3, "a thing", "mk")
    assert e.value.reason == reason


def test_a_file_that_is_not_json_names_why(tmp_path: Path) -> None:
    path = tmp_path / "m.json"
    path.write_text("{", encoding="utf-8")
    with pytest.raises(VersionedFileError, match=r"^not JSON \(Expecting property name"):
        read_versioned(path, "f", 3, "a thing")
    with pytest.raises(VersionedFileError,
                       match=r"^cannot read the thing \(No such file or directory\)$"):
        read_versioned(tmp_path / "missing.json", "f", 3, "a thing")


def test_a_boolean_is_no_version_one() -> None:
    """``"version": true`` read as version 1 (True == 1 in Python)."""
    with pytest.raises(VersionedFileError, match="version true is not supported"):
        check_versioned({"format": "f", "version": True}, "f", 1, "a thing")
    assert check_versioned({"format": "f", "version": 1}, "f", 1, "a thing")["version"] == 1
