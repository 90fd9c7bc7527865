"""The one exception hierarchy of snapfit.

Every error that snapfit raises on purpose derives from :class:`SnapfitError`. Each
subclass carries structured fields, so callers (the CLI, tests, an editor plugin) never
have to parse a message to know what went wrong.

This module sits in ``dsl`` because ``dsl`` is the bottom layer: every other package may
import it, and it imports nothing of theirs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


class SnapfitError(Exception):
    """Root of every error snapfit raises on purpose."""


@dataclass(frozen=True)
class SourcePos:
    """A position in a task file: 1-based line and column.

    ``key``: for a task text kept inside another file (a sweep's ``sweep.json`` holds the
    text its seeds ran at its key ``source``: :mod:`dsl.embedded`), that key of ``file``;
    ``line`` and ``col`` then count in the text the key holds, not in ``file``. Empty for
    a task file itself.
    """

    file: str
    line: int
    col: int
    key: str = ""

    def __str__(self) -> str:
        if self.key:
            # Words, not file:line:col: an editor would open the host file at a line of
            # its own (all of a JSON file's text is on one line of it).
            return f"{self.file}: {self.key}, line {self.line}, column {self.col}"
        return f"{self.file}:{self.line}:{self.col}"


@dataclass(frozen=True)
class WrongDims:
    """A quantity of the wrong dimension, as its diagnostic records it: ``written``, the
    unit as written (for a bare parameter, its name: ``contact_gain``), and ``got``, the
    dimension it has, in words. :mod:`dsl.param_misuse` groups the uses of one parameter
    by these fields, not by the message's text."""

    written: str
    got: str


@dataclass(frozen=True)
class Diagnostic:
    """One problem found in a task file.

    ``severity`` is ``"error"``, ``"warning"`` or ``"note"`` (no fault, but worth knowing:
    ``check --strict`` does not count it); ``key_path`` is the dotted path of the offending
    key (``states.find_floor.until[0]``) where one applies; ``source_line`` is the text of
    the line, for the caret excerpt.
    """

    message: str
    pos: SourcePos | None = None
    key_path: str = ""
    severity: str = "error"
    source_line: str = ""
    hint: str = ""
    wrong_dims: WrongDims | None = None

    def render(self) -> str:
        """The human text: ``file:line:col: error: message``, excerpt with caret, hint."""
        where = f"{self.pos}: " if self.pos is not None else ""
        path = f" [{self.key_path}]" if self.key_path else ""
        lines = [f"{where}{self.severity}: {self.message}{path}"]
        if self.source_line and self.pos is not None:
            # The window first, then the control characters (a NUL, say, would garble the
            # terminal: shown as '?'): each of 5,000 errors on one 34 KB line cleaned the
            # whole line, 170 million characters.
            shown, col = _window(self.source_line.rstrip(), self.pos.col)
            shown = "".join(c if c == "\t" or c >= " " else "?" for c in shown)
            lines.append(f"    {shown}")
            lines.append("    " + " " * max(col - 1, 0) + "^")
        if self.hint:
            lines.append(f"    hint: {self.hint}")
        return "\n".join(lines)


# The widest excerpt of a source line shown under a message, in characters.
_EXCERPT = 100


def _window(line: str, col: int) -> tuple[str, int]:
    """At most _EXCERPT characters of ``line`` around column ``col``, and the caret's column
    in them: a line of 5,000 'not's is shown as its part around the caret."""
    if len(line) <= _EXCERPT:
        return line, col
    start = min(max(col - 1 - _EXCERPT // 2, 0), len(line) - _EXCERPT)
    head = "..." if start > 0 else ""
    tail = "..." if start + _EXCERPT < len(line) else ""
    return head + line[start:start + _EXCERPT] + tail, col - start + len(head)


# Unit suffixes of model field names, longest first: the words a task file uses are the
# names without them (``gain_si`` is written ``gain``, ``after_s`` is ``after``).
_FIELD_SUFFIXES = ("_rad_per_s_nm", "_m_per_s_n", "_rad_s", "_per_s", "_si", "_nm", "_rad",
                   "_s", "_n", "_m")


def validation_words(err: Any) -> str:
    """The message of one pydantic error (``ValidationError.errors()`` entry) without the
    "Value error, " that pydantic puts before a validator's own words."""
    return str(err["msg"]).removeprefix("Value error, ")


def field_word(field: str) -> str:
    """The task-file word for a model field name: its unit suffix dropped."""
    for suffix in _FIELD_SUFFIXES:
        if field.endswith(suffix) and len(field) > len(suffix):
            return field[: -len(suffix)]
    return field


def retagged(diagnostics: list[Diagnostic], path: str) -> list[Diagnostic]:
    """A sub-parser's diagnostics (expressions) taken over at ``path``, where they have none."""
    return [Diagnostic(d.message, d.pos, key_path=d.key_path or path, severity=d.severity,
                       hint=d.hint) for d in diagnostics]


@dataclass(frozen=True)
class Problem:
    """Why a value is wrong, before it has a place in the file: the message, and for a
    quantity of the wrong dimension its :class:`WrongDims` (``dsl.yaml.reader.dims_problem``)."""

    message: str
    wrong_dims: WrongDims | None = None

    @staticmethod
    def of(why: str | Problem) -> Problem:
        return why if isinstance(why, Problem) else Problem(why)

    def at(self, pos: SourcePos | None, key_path: str, hint: str = "",
           severity: str = "error") -> Diagnostic:
        """The diagnostic of this problem at ``pos`` (key path ``key_path``)."""
        return Diagnostic(self.message, pos, key_path=key_path, severity=severity, hint=hint,
                          wrong_dims=self.wrong_dims)


class TaskFileError(SnapfitError):
    """A task file (or a task built in code) is invalid. Carries every diagnostic found."""

    def __init__(self, diagnostics: list[Diagnostic]) -> None:
        self.diagnostics = list(diagnostics)
        super().__init__("\n".join(d.render() for d in self.diagnostics))

    def __reduce__(self) -> tuple[type[TaskFileError], tuple[Any, ...]]:
        # Rebuilt from its diagnostics, not its message, so the error crosses a process
        # pool (a sweep's worker) whole. A subclass with fields of its own rebuilds from
        # them (its constructor's arguments: dsl.params.ParamError).
        return (type(self), (self.diagnostics,))

    @property
    def first(self) -> Diagnostic:
        return self.diagnostics[0]


class TaskWarning(UserWarning):
    """A warning about a task built in Python (``TaskBuilder.build()``), shown through
    Python's ``warnings`` so that it reaches the user; the diagnostics stay in
    ``TaskBuilder.warnings``."""
