"""Read the preparatory trials' dataset (``snapfit.peg_dataset`` version 1, JSON lines).

Line 1 is the header: ``{"format": "snapfit.peg_dataset", "version": 1, "task": ...,
"elements": [...], "channels": ["Fy", "Fz", "Mtheta", "y", "z", "theta"],
"sample_period_s": ...}`` with,
where the preparation measured it, ``"initial_concept"``: state -> probability or count. Every
further line is one trial: ``{"element", "seed", "intended_state", "initial_state",
"next_state", "end_reason", "series": {channel: [values, SI]}, "duration_s"}``; other keys
are ignored. A row whose element never ran (``end_reason`` ``not_run``) or whose start the
ground truth could not name (``initial_state`` null) is left out; a trial the safety limits
stopped (``end_reason`` ``abort:...``) ends in :data:`ABORTED`. Every defect is a
:class:`learn.errors.ModelError` whose path is ``FILE:LINE``. :func:`read_lines` is the one
reading of the file (a pipe, a file too large, a line that is not JSON refused as every
JSON file's are: :mod:`dsl.json_files`) and of its header (:func:`header_problem`, the one
check of its format, version and keys): ``snapfit.prepare.dataset`` reads through it too.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from dsl.json_files import JsonFileError, JsonLineError, read_json_lines
from dsl.key_paths import key_path
from dsl.observation_model import FloatArray
from dsl.versioned import VersionedFileError, check_versioned
from learn.errors import ModelError

DATASET_FORMAT = "snapfit.peg_dataset"
DATASET_VERSION = 1
HEADER_KEYS = ("format", "version", "task", "elements", "channels", "sample_period_s")
"""The keys every header has (docs/peg_dataset.md); ``initial_concept`` where measured."""
NOT_RUN = "not_run"
ABORTED = "aborted"
"""The next state of a trial the safety limits stopped (``end_reason`` ``abort:...``): a
dead end, whatever contact the peg was left in, since a real run stops there."""


@dataclass(frozen=True)
class Trial:
    """One row: an element applied once, from a contact state to the next."""

    element: str
    seed: int
    initial_state: str
    """The contact state the ground truth named at the element's start."""
    next_state: str
    """The state it named at the end (:data:`ABORTED` for a safety stop)."""
    end_reason: str
    """How the element ended: its step done, a stop's reason, or ``abort:...``."""
    series: dict[str, FloatArray]
    """Each channel's samples over the element, SI units (N, N m, m)."""


@dataclass(frozen=True)
class Dataset:
    """A dataset file read whole: the header's fields and the trials kept."""

    path: str
    task: str
    """The task file the trials ran (the header's ``task``)."""
    elements: tuple[str, ...]
    channels: tuple[str, ...]
    sample_period_s: float
    """Time between two samples of a series [s]."""
    initial_concept: dict[str, float]
    """Contact state -> probability of the state the first element starts in."""
    trials: tuple[Trial, ...]
    left_out: int = 0
    """Rows that teach nothing (:func:`_left_out`)."""


def _field(row: dict[str, Any], key: str, kind: type | tuple[type, ...], where: str) -> Any:
    if key not in row:
        raise ModelError(where, f"missing key {key!r}")
    value = row[key]
    if not isinstance(value, kind) or isinstance(value, bool):
        names = kind.__name__ if isinstance(kind, type) else " or ".join(k.__name__ for k in kind)
        raise ModelError(where, f"{key!r} must be {names}, got {value!r}"[:200])
    return value


def _concept(raw: Any, where: str) -> dict[str, float]:
    """The header's ``initial_concept``: state -> weight, or the preparation's record of it,
    ``{"from": "S0", "element": "Downward", "trials": N, "next_states": {state: count}}``."""
    if raw is None:
        return {}
    if isinstance(raw, dict) and "next_states" in raw:
        raw = raw["next_states"]
    if not isinstance(raw, dict) or not raw:
        raise ModelError(where, "'initial_concept' must be a non-empty object state -> weight "
                         "(or hold one as 'next_states')")
    out: dict[str, float] = {}
    for state, w in raw.items():
        if isinstance(w, bool) or not isinstance(w, int | float) or not w >= 0:
            raise ModelError(where, f"{key_path('initial_concept', state)} must be a number >= 0")
        out[str(state)] = float(w)
    total = sum(out.values())
    if total <= 0:
        raise ModelError(where, "initial_concept sums to 0")
    return {s: w / total for s, w in out.items() if w > 0}


def header_problem(head: object) -> str | None:
    """What keeps a dataset's first line from being a header this snapfit reads, or None:
    not a ``snapfit.peg_dataset`` object, another version (in the words of every versioned
    file, :func:`dsl.versioned.check_versioned`: ``true`` is no version 1), or one of
    :data:`HEADER_KEYS` missing. The keys' values are the reader's to check."""
    try:
        header = check_versioned(head, DATASET_FORMAT, DATASET_VERSION, "a peg dataset",
                                 "assembly-run prepare")
    except VersionedFileError as e:
        return e.reason
    missing = [k for k in HEADER_KEYS if k not in header]
    return f"the header lacks {', '.join(missing)}" if missing else None


@dataclass(frozen=True)
class DatasetLines:
    """A dataset file as :func:`read_lines` reads it: the header, checked, and each further
    line's object with its line number, as written (a reader checks the rows it needs)."""

    path: str
    header: dict[str, Any]
    header_line: int
    channels: tuple[str, ...]
    elements: tuple[Any, ...]
    sample_period_s: float
    rows: tuple[tuple[int, dict[str, Any]], ...]

    def at(self, line: int) -> str:
        """``FILE:LINE``, the place a refusal of a line names."""
        return f"{self.path}:{line}"


def read_lines(path: Path) -> DatasetLines:
    """The one reading of a dataset file, for both its readers (:func:`read_dataset` and
    ``snapfit.prepare.dataset``'s check of a file it wrote): the file refused as every JSON
    file is (:func:`dsl.json_files.read_json_lines`: a folder, a pipe, a file too large, a
    line that is not UTF-8 or not JSON, that line named), then the header
    (:func:`header_problem`, and its channels, elements and sample period), then every row
    that is not a JSON object. A :class:`ModelError` whose path is ``FILE:LINE`` where a
    line is at fault."""
    try:
        lines = read_json_lines(path, "a peg dataset")
    except JsonLineError as e:
        raise ModelError(f"{path}:{e.line}", e.reason) from None
    except JsonFileError as e:
        raise ModelError(str(path), str(e)) from None
    if not lines:
        raise ModelError(str(path), "empty: no header line")
    number, head = lines[0]
    where = f"{path}:{number}"
    if (problem := header_problem(head)) is not None:
        raise ModelError(where, problem)
    channels = tuple(_field(head, "channels", list, where))
    elements = tuple(_field(head, "elements", list, where))
    period = float(_field(head, "sample_period_s", (int, float), where))
    if not channels or not all(isinstance(c, str) for c in channels):
        raise ModelError(where, "'channels' must be a non-empty list of names")
    if not 0 < period < math.inf:  # NaN fails this too
        raise ModelError(where, "'sample_period_s' must be a finite number > 0")
    for n, row in lines[1:]:
        if not isinstance(row, dict):
            raise ModelError(f"{path}:{n}", "a line must be a JSON object (a trial)")
    return DatasetLines(str(path), head, number, channels, elements, period,
                        tuple(lines[1:]))


def read_dataset(path: Path) -> Dataset:
    """The dataset at ``path`` (:func:`read_lines`), its trials checked line by line."""
    lines = read_lines(path)
    rows = lines.rows
    trials = [_trial(row, lines.at(n), lines.channels, lines.elements) for n, row in rows
              if not _left_out(row)]
    if not trials:
        raise ModelError(str(path), "no trials after the header")
    head = lines.header
    return Dataset(str(path), str(head["task"]), tuple(map(str, lines.elements)),
                   lines.channels, lines.sample_period_s,
                   _concept(head.get("initial_concept"), lines.at(lines.header_line)),
                   tuple(trials), len(rows) - len(trials))


def _left_out(row: dict[str, Any]) -> bool:
    """A row that teaches nothing: its element never ran, or the ground truth could not say
    where it started."""
    return row.get("end_reason") == NOT_RUN or ("initial_state" in row
                                                and row["initial_state"] is None)


def _trial(row: dict[str, Any], where: str, channels: tuple[str, ...],
           elements: tuple[Any, ...]) -> Trial:
    element = _field(row, "element", str, where)
    if element not in elements:
        raise ModelError(where, f"element {element!r} is not in the header's {list(elements)}")
    raw = _field(row, "series", dict, where)
    series: dict[str, FloatArray] = {}
    for c in channels:
        values = raw.get(c)
        if not isinstance(values, list) or not values:
            raise ModelError(where, f"{key_path('series', c)} must be a non-empty list of numbers")
        try:
            arr = np.asarray(values, dtype=float)
        except (TypeError, ValueError):
            raise ModelError(where, f"{key_path('series', c)} holds a value that is not a "
                                    "number") from None
        if arr.ndim != 1 or not np.all(np.isfinite(arr)):
            raise ModelError(where, f"{key_path('series', c)} must be finite numbers")
        series[c] = arr
    reason = str(row.get("end_reason", ""))
    nxt = _field(row, "next_state", str, where)
    return Trial(element, int(_field(row, "seed", int, where)),
                 _field(row, "initial_state", str, where),
                 ABORTED if reason.startswith("abort:") else nxt, reason, series)


def merge_datasets(parts: list[Dataset]) -> Dataset:
    """Several datasets of one task as one: their trials together (a preparation's
    recipe trials and the tree runs of a second pass, docs/peg_tree.md). They must name
    the same elements, channels and sample period; the initial concept is the first one
    that has one."""
    first = parts[0]
    for d in parts[1:]:
        for what, a, b in (("elements", first.elements, d.elements),
                           ("channels", first.channels, d.channels),
                           ("sample_period_s", first.sample_period_s, d.sample_period_s)):
            if a != b:
                raise ModelError(d.path, f"its {what} {b!r} differ from {first.path}'s {a!r}: "
                                 "only datasets of the same preparation can be learned together")
    if len(parts) == 1:
        return first
    return Dataset(" + ".join(d.path for d in parts), first.task, first.elements,
                   first.channels, first.sample_period_s,
                   next((d.initial_concept for d in parts if d.initial_concept), {}),
                   tuple(t for d in parts for t in d.trials), sum(d.left_out for d in parts))
