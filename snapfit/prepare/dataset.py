"""The preparatory dataset: JSON lines, a header line then one line per trial.

The format (``snapfit.peg_dataset``, version 1) is documented in docs/peg_dataset.md; the
``learn observation`` command reads exactly these keys, so they do not change within a
version (keys may be added). :func:`read_dataset` checks a file against it, read by the
reader ``learn observation`` reads it with (:func:`learn.peg_dataset.read_lines`: the
file, its lines and its header refused in the same words).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from learn.errors import ModelError
from learn.peg_dataset import DATASET_FORMAT as FORMAT
from learn.peg_dataset import DATASET_VERSION as VERSION
from learn.peg_dataset import read_lines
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
    """The header and the rows of a dataset file, checked against the format: read as
    ``learn observation`` reads it (:func:`learn.peg_dataset.read_lines`: the same refusals
    of the file, its lines and its header, in the same words), every row then holding
    :data:`ROW_KEYS` and a series of each of the header's channels."""
    try:
        lines = read_lines(path)
    except ModelError as e:
        raise DatasetError(str(e)) from None
    for n, row in lines.rows:
        lacks = [k for k in ROW_KEYS if k not in row]
        if lacks:
            raise DatasetError(f"{lines.at(n)}: the row lacks {', '.join(lacks)}")
        series = row["series"]
        if not isinstance(series, dict) or set(series) != set(lines.channels):
            shown = sorted(series) if isinstance(series, dict) else repr(series)[:60]
            raise DatasetError(f"{lines.at(n)}: the series are {shown}, the header's "
                               f"channels {list(lines.channels)}")
    return lines.header, [row for _, row in lines.rows]
