"""The preparatory dataset: JSON lines, a header line then one line per trial.

The format (``snapfit.peg_dataset``, version 1) is documented in docs/peg_dataset.md; the
``learn observation`` command reads exactly these keys, so they do not change within a
version (keys may be added). :func:`read_dataset` checks a file against it, its header by
the check ``learn observation``'s reader makes (:func:`learn.peg_dataset.header_problem`).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from dsl.json_files import JsonFileError, parse_json
from learn.peg_dataset import DATASET_FORMAT as FORMAT
from learn.peg_dataset import DATASET_VERSION as VERSION
from learn.peg_dataset import header_problem
from snapfit.errors import UsageError

ROW_KEYS = ("element", "seed", "intended_state", "initial_state", "next_state", "end_reason",
            "series", "duration_s")
"""Every row has these keys (docs/peg_dataset.md)."""


class DatasetError(UsageError):
    """A file that is not a readable ``snapfit.peg_dataset`` of this version."""


def write_dataset(path: Path, header: dict[str, Any], rows: list[dict[str, Any]]) -> Path:
    """Write ``header`` then ``rows`` as JSON lines, atomically (a temporary name renamed
    into place: the file is complete or absent)."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with tmp.open("w", encoding="utf-8") as f:
        f.write(json.dumps({"format": FORMAT, "version": VERSION, **header}) + "\n")
        for row in rows:
            f.write(json.dumps(row, separators=(",", ":")) + "\n")
    os.replace(tmp, path)
    return path


def read_dataset(path: Path) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """The header and the rows of a dataset file, checked against the format."""
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as e:
        raise DatasetError(f"{path}: cannot read the dataset ({e})") from e
    try:
        items = [parse_json(line) for line in lines if line.strip()]
    except JsonFileError as e:
        raise DatasetError(f"{path}: not JSON lines ({e})") from e
    if not items:
        raise DatasetError(f"{path}: empty: no header line")
    header = items[0]
    if (problem := header_problem(header)) is not None:
        first = next(n for n, line in enumerate(lines, start=1) if line.strip())
        raise DatasetError(f"{path}:{first}: {problem}")
    rows = items[1:]
    for n, row in enumerate(rows, start=2):
        if not isinstance(row, dict):
            raise DatasetError(f"{path}:{n}: a row is a JSON object")
        lacks = [k for k in ROW_KEYS if k not in row]
        if lacks:
            raise DatasetError(f"{path}:{n}: the row lacks {', '.join(lacks)}")
        if set(row["series"]) != set(header["channels"]):
            raise DatasetError(f"{path}:{n}: the series are {sorted(row['series'])}, the "
                               f"header's channels {header['channels']}")
    return header, rows
