"""Normalise the layout of a ``.task`` file, keeping its comments and its meaning.

The file is read into its Task (``dsl.text.front``) and written again in the canonical
layout (``dsl.text.writer``), with every quantity as its author spelt it. Each comment is
tied to a statement: a comment at the end of a line to the last statement on that line, a
comment on a line of its own to the next statement in the file (or to the end of the file).
The writer's lines carry the key paths of their statements, so each comment goes back next
to its statement, however the statements moved. Formatting a formatted file changes nothing.

The static checks are not run: a file with a wrong state name formats, and keeps its error.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

from dsl.elements import expand
from dsl.text.front import parse_task
from dsl.text.writer import INDENT, Line, task_lines


@dataclass(frozen=True)
class Comment:
    """A comment as found: 1-based line and column, its text (from '#'), where it sits."""

    line: int
    col: int
    text: str
    trailing: bool
    # A blank line follows this comment in the file (kept between it and its statement).
    gap_after: bool = False


def find_comments(text: str) -> list[Comment]:
    """Every comment of ``.task`` text. A '#' inside "..." is text, not a comment."""
    lines = text.split("\n")
    found = []
    for n, line in enumerate(lines, start=1):
        quoted = False
        i = 0
        while i < len(line):
            ch = line[i]
            if quoted and ch == "\\":
                i += 1  # the escaped character cannot end the text
            elif ch == '"':
                quoted = not quoted
            elif ch == "#" and not quoted:
                after = lines[n] if n < len(lines) else ""
                found.append(Comment(n, i + 1, line[i:].rstrip(), bool(line[:i].strip()),
                                     gap_after=not after.strip()))
                break
            i += 1
    return found


class _Placement:
    """Which statement (key path) each comment belongs to, before or after its line."""

    def __init__(self, anchors: list[tuple[int, int, str]], written: set[str]) -> None:
        self.order = sorted(a for a in anchors if a[2] in written)
        self.keys = [(line, col) for line, col, _ in self.order]
        self.before: dict[str, list[Comment]] = {}
        self.after: dict[str, list[Comment]] = {}
        self.end: list[Comment] = []

    def place(self, c: Comment) -> None:
        if c.trailing:
            on_line = [a for a in self.order if a[0] == c.line and a[1] < c.col]
            if on_line:
                self.after.setdefault(on_line[-1][2], []).append(c)
                return
        i = bisect.bisect_left(self.keys, (c.line, c.col))
        if i < len(self.order):
            self.before.setdefault(self.order[i][2], []).append(c)
        else:
            self.end.append(c)


def _render(lines: list[Line], p: _Placement) -> str:
    out: list[str] = []

    def blank() -> None:
        if out and out[-1] != "":
            out.append("")

    def comment_block(comments: list[Comment], indent: str) -> None:
        for c in comments:
            out.append(indent + c.text)
            if c.gap_after:
                blank()

    for line in lines:
        indent = INDENT * line.depth
        if line.blank_before:
            blank()
        before = [c for a in line.anchors for c in p.before.get(a, [])]
        after = [c for a in line.anchors for c in p.after.get(a, [])]
        # Several trailing comments cannot share one line: all but the last go above it.
        comment_block(sorted(before + after[:-1], key=lambda c: (c.line, c.col)), indent)
        tail = f"  {after[-1].text}" if after else ""
        out.append(indent + line.text + tail)
    if p.end:
        blank()
        comment_block(p.end, "")
    while out and out[-1] == "":
        out.pop()
    return "\n".join(out) + "\n"


def format_task(text: str, filename: str = "<text>") -> str:
    """``.task`` text in the canonical layout, with its comments; raises TaskFileError if the
    text does not parse (syntax or structure; the static checks are not run)."""
    text = text.removeprefix("\ufeff")  # a byte-order mark, as dsl.load skips it
    task, source = parse_task(text, filename)
    task = expand(task)  # as the loaders do: the writer writes a running state's own part
    lines = task_lines(task, source.spelled.get)
    written = {a for line in lines for a in line.anchors}
    placement = _Placement(source.anchors, written)
    for c in find_comments(text):
        placement.place(c)
    return _render(lines, placement)


__all__ = ["Comment", "find_comments", "format_task"]
