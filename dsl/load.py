"""The entry points: task text or file -> a checked :class:`~dsl.model.Task`.

``load`` and ``load_text`` raise :class:`~dsl.errors.TaskFileError` with every error found
(syntax, structure, units, names, the state machine) and keep the warnings on the side:
:func:`check` returns them for a task already built.
"""

from __future__ import annotations

import dataclasses
import json
import os
import re
from collections.abc import Mapping
from pathlib import Path

from dsl.bounded_files import RefusedFileError, opened_regular
from dsl.checks import check_task, setpoint_units
from dsl.elements import expand
from dsl.errors import Diagnostic, SourcePos, TaskFileError
from dsl.limits import MAX_DIGITS, MAX_FILE_BYTES, exceeded
from dsl.model import Task
from dsl.name_suggestions import closest
from dsl.param_misuse import collapsed
from dsl.params import ParamError, ParamTable, check_params
from dsl.pending import with_pending
from dsl.source_map import SourceMap
from dsl.text.front import parse_task
from dsl.yaml.front import parse_yaml

SYNTAXES = ("yaml", "task")


def _sorted(diags: list[Diagnostic]) -> list[Diagnostic]:
    """File order; diagnostics without a position last, in the order they were found."""
    def key(d: Diagnostic) -> tuple[int, int, int]:
        return (0, d.pos.line, d.pos.col) if d.pos is not None else (1, 0, 0)
    return sorted(diags, key=key)


def _locate(diags: list[Diagnostic], text: str, source: SourceMap | None) -> list[Diagnostic]:
    """Fill in positions from the source map and the source line for the caret excerpt."""
    lines = text.splitlines()
    out = []
    for d in diags:
        pos = d.pos
        if pos is None and source is not None and d.key_path:
            pos = source.find(d.key_path)
        line = ""
        if pos is not None and 1 <= pos.line <= len(lines):
            line = lines[pos.line - 1]
        out.append(dataclasses.replace(d, pos=pos, source_line=d.source_line or line))
    return _sorted(out)


def _split(diags: list[Diagnostic]) -> tuple[list[Diagnostic], list[Diagnostic]]:
    errors = [d for d in diags if d.severity == "error"]
    return errors, [d for d in diags if d.severity != "error"]


def load_with_warnings(text: str, filename: str, syntax: str = "yaml",
                       params: Mapping[str, str] | None = None, pending: str | None = None
                       ) -> tuple[Task, list[Diagnostic]]:
    """Parse and check task text; return the task and its warnings.

    ``pending``: a state the run will pause at (``run --until``) that may be a transition
    target not written yet; it gets a placeholder (``dsl.pending``).

    ``params`` overrides parameters for this run (name -> value text, ``"30 N"``); an
    override of an undeclared parameter, or with another dimension, is a
    :class:`dsl.params.ParamError`. Raises TaskFileError with every error (and no warnings)
    when the text is not valid.
    """
    if syntax not in SYNTAXES:
        raise TaskFileError([Diagnostic(f"unknown syntax '{syntax}'; syntaxes are "
                                        f"{', '.join(SYNTAXES)}", SourcePos(filename, 1, 1))])
    # Some editors start a UTF-8 file with a byte-order mark; it is no part of the text.
    text = text.removeprefix("\ufeff")
    if "\r" in text and "\n" not in text:
        # Old Mac line ends (CR alone): the .task grammar saw one line ("the file is empty").
        text = text.replace("\r", "\n")
    _check_size(len(text.encode("utf-8", "surrogatepass")), text, filename)
    _check_digits(text, filename)
    table = ParamTable(overrides=dict(params or {}))
    try:
        if syntax == "task":
            task, front = parse_task(text, filename, table)
            source, quantities = front.source, front.quantities
        else:
            task, reader = parse_yaml(text, filename, table)
            source, quantities = reader.source, reader.quantities
    except ParamError:  # the run's override, placed in no file: as raised
        raise
    except TaskFileError as e:
        raise TaskFileError(_locate(collapsed(e.diagnostics, table.params), text,
                                    None)) from None
    table.check_overrides()
    task = expand(task)  # states that run a task element, written out (dsl.elements)
    if pending is not None:
        task = with_pending(task, pending)
    found = setpoint_units(task, quantities) + check_task(task) + check_params(task)
    errors, warnings = _split(_locate(collapsed(found, table.params), text, source))
    if errors:
        raise TaskFileError(errors)
    return task.with_source_map(source), [_override_note(w, table) for w in warnings]


def _override_note(warning: Diagnostic, table: ParamTable) -> Diagnostic:
    """An unused parameter that ``--param`` overrides: the warning says the override
    changes nothing (a literal where the parameter was meant leaves the run as it was)."""
    name = warning.key_path.removeprefix("params.") if warning.key_path else ""
    if name not in table.overrides or not warning.message.endswith("is never used"):
        return warning
    return dataclasses.replace(
        warning, message=f"{warning.message}, so --param {name}={table.overrides[name]} "
                         f"changes nothing",
        hint=f"use '{name}' where its value is written, or leave out the --param")


def load_text(text: str, filename: str = "<text>", syntax: str = "yaml") -> Task:
    """Parse and check task text. Raises TaskFileError with every error found."""
    return load_with_warnings(text, filename, syntax)[0]


def _position(text: str, index: int, filename: str) -> SourcePos:
    """The line and column (1-based, in characters) of character ``index`` of ``text``."""
    line_start = text.rfind("\n", 0, index) + 1
    return SourcePos(filename, text.count("\n", 0, index) + 1, index - line_start + 1)


def _line_at(text: str, index: int, pos: SourcePos) -> str:
    """The line of ``text`` that character ``index`` (at ``pos``) is on, without its end."""
    start, end = index - (pos.col - 1), text.find("\n", index)
    return text[start:end if end >= 0 else len(text)]


_DIGIT_RUN = re.compile(rf"[0-9]{{{MAX_DIGITS + 1},}}")


def _check_digits(text: str, filename: str) -> None:
    """Refuse a run of more than MAX_DIGITS digits, at its first digit (a 5,000-digit
    integer was a ValueError of Python's past every reader: exit 3)."""
    run = _DIGIT_RUN.search(text)
    if run is not None:
        pos = _position(text, run.start(), filename)
        raise TaskFileError([Diagnostic(
            exceeded("a number of", run.end() - run.start(), MAX_DIGITS, "digits")
            + " (MAX_DIGITS)", pos, source_line=_line_at(text, run.start(), pos),
            hint="no quantity needs so many digits: write 1e308 or less, with its unit")])


def _check_size(size: int, text: str, filename: str) -> None:
    """Refuse a file larger than MAX_FILE_BYTES, at the first character past the limit."""
    if size > MAX_FILE_BYTES:
        head = text[:MAX_FILE_BYTES].encode("utf-8", "surrogatepass")[:MAX_FILE_BYTES]
        at = len(head.decode("utf-8", "ignore"))
        pos = _position(text, at, filename)
        raise TaskFileError([Diagnostic(
            exceeded("the task file has", size, MAX_FILE_BYTES, "bytes")
            + " (MAX_FILE_BYTES); it goes past the limit here", pos,
            source_line=_line_at(text, at, pos))])


def _decode(data: bytes, filename: str) -> str:
    """UTF-8 text of a file; a byte that is not UTF-8 is an error at its line and column."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        before = data[:e.start].decode("utf-8", "replace")
        raise TaskFileError([Diagnostic(
            f"byte 0x{data[e.start]:02x} is not UTF-8 text ({e.reason})",
            _position(before, len(before), filename),
            source_line=data.split(b"\n")[before.count("\n")].decode("utf-8", "replace"),
            hint="task files are UTF-8; re-save the file as UTF-8 in the editor")]) from e


def _read(path: str | Path) -> str:
    try:
        # A pipe or a device is refused before it is opened, and a file swapped for one
        # after that check on the descriptor opened (dsl.bounded_files): a read that may
        # never end (st_size says 0 for them).
        with opened_regular(path) as f:
            size = os.fstat(f.fileno()).st_size
            if size > MAX_FILE_BYTES:
                # Read no more than a little past the limit: enough to say where it is passed.
                head = f.read(MAX_FILE_BYTES + 1)
                _check_size(size, head.decode("utf-8", "replace"), str(path))
            data = f.read()
    except RefusedFileError as e:
        raise TaskFileError([Diagnostic(f"cannot read the task file {path}: {e}", None)]) from None
    except OSError as e:
        reason = e.strerror or str(e)
        if isinstance(e, FileNotFoundError):
            reason += _sibling_hint(Path(path))
        # No line of a file that was not read: the message names the file instead.
        raise TaskFileError([Diagnostic(f"cannot read the task file {path}: {reason}",
                                        None)]) from e
    return _decode(data, str(path))


SYNTAX_SUFFIXES = {"yaml": (".yaml", ".yml"), "task": (".task",)}
"""The suffixes of a task file in each syntax (a file of another suffix is read as YAML)."""


def _sibling_hint(path: Path) -> str:
    """`` (did you mean 'tasks/estop_button.task'?)`` for a task file beside a missing
    ``path`` whose name is close to its (a typo), else ``""``."""
    suffixes = tuple(x for xs in SYNTAX_SUFFIXES.values() for x in xs)
    try:
        names = sorted(p.name for p in path.parent.iterdir()
                       if p.suffix in suffixes and p.is_file())
    except OSError:  # the folder is missing too, or cannot be listed
        return ""
    near = closest(path.name, names)
    return "" if near is None else f" (did you mean '{path.with_name(near)}'?)"


def syntax_of(path: str | Path) -> str:
    """The syntax of a task file by its extension: ``"task"`` for ``.task``, else ``"yaml"``."""
    return "task" if Path(path).suffix in SYNTAX_SUFFIXES["task"] else "yaml"


def load(path: str | Path, params: Mapping[str, str] | None = None) -> Task:
    """Load and check a task file (``.yaml``/``.yml`` or ``.task``, by its extension);
    ``params`` overrides parameters (see :func:`load_with_warnings`).

    Raises TaskFileError on any error.
    """
    return load_file_with_warnings(path, params)[0]


def load_file_with_warnings(path: str | Path, params: Mapping[str, str] | None = None,
                            pending: str | None = None) -> tuple[Task, list[Diagnostic]]:
    """Load and check a task file; return it with its warnings, each with its source line.
    ``pending``: as :func:`load_with_warnings`."""
    try:
        task, warnings = load_with_warnings(_read(path), str(path), syntax_of(path), params,
                                            pending)
    except ParamError:  # the run's override, not the file's: as raised
        raise
    except TaskFileError as e:
        raise TaskFileError(_with_suffix_hint(e.diagnostics, path)) from None
    _LOADED.pop(_key(path), None)
    _LOADED[_key(path)] = task
    while len(_LOADED) > _KEEP_LOADED:
        del _LOADED[next(iter(_LOADED))]  # the oldest load
    return task, warnings


# The last task loaded from each file (by absolute path), so that an error found after the
# load (dsl.relocate) is placed with the source map the load recorded; a few files at most.
_LOADED: dict[str, Task] = {}
_KEEP_LOADED = 16


def _key(path: str | Path) -> str:
    return os.path.abspath(path)


def loaded(path: str | Path) -> Task | None:
    """The task last loaded (by :func:`load`, :func:`load_file_with_warnings`) from the file
    at ``path`` in this process, with its source map; None if none was."""
    return _LOADED.get(_key(path))


def _with_suffix_hint(diags: list[Diagnostic], path: str | Path) -> list[Diagnostic]:
    """A file that is not YAML read as YAML because of its suffix (a ``.task`` text saved
    as ``r.txt``): say that the suffix picks the syntax."""
    suffix = Path(path).suffix
    known = (*SYNTAX_SUFFIXES["yaml"], *SYNTAX_SUFFIXES["task"])
    if suffix in known or not diags[0].message.startswith("invalid YAML"):
        return diags
    note = (f"the suffix picks the syntax: '{suffix or '(none)'}' is read as YAML; a file in "
            "the .task syntax must end in .task")
    first = diags[0]
    hint = f"{first.hint}; {note}" if first.hint else note
    return [dataclasses.replace(first, hint=hint), *diags[1:]]


def check(task: Task) -> list[Diagnostic]:
    """The warnings of a task; raises TaskFileError if the task has errors.

    For a task built in code, or to see the warnings of a loaded one (positions are the
    nodes' own; source lines are not known here).
    """
    errors, warnings = _split(_sorted(check_task(task)))
    if errors:
        raise TaskFileError(errors)
    return warnings


def to_json(task: Task) -> str:
    """The task as JSON, in model order, without source positions (the golden format)."""
    return json.dumps(task.to_json_dict(), indent=2)
