"""``.task`` text -> Lark parse tree, with layout tokens and plain syntax-error messages.

The grammar is ``dsl/task.lark`` (package data), compiled once, on first use; it imports
the expression rules of ``dsl/expressions.lark``. Indentation is turned into ``_INDENT``
and ``_DEDENT`` tokens by :class:`_Layout`, whose state lives in one ``process`` call (so
one compiled parser serves any number of parses).

When the file does not parse, every top-level block is parsed on its own (the other
blocks blanked out, so line numbers stay), and the first error of each failing block is
reported: independent mistakes in two states are both shown.
"""

from __future__ import annotations

import dataclasses
import functools
import re
from collections.abc import Iterator
from importlib import resources

from lark import Lark, Token, Tree
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from dsl import model as m
from dsl.errors import Diagnostic, SourcePos, TaskFileError
from dsl.fields import quantity_fields
from dsl.name_suggestions import did_you_mean
from dsl.parser_cache import ParserSpec, cached_parser
from dsl.robot_spec import Limits, RobotSpec
from dsl.scene_spec import SensorSpec
from dsl.units import non_ascii_sign


class LayoutError(Exception):
    """Internal: bad indentation, found while turning line starts into block tokens."""

    def __init__(self, message: str, line: int, col: int, hint: str = "",
                 began: int | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.line = line
        self.col = col
        self.hint = hint
        self.began = began
        """A line the hint names as ``{began}`` (shifted with the text it was found in)."""

    def hint_at(self, offset: int) -> str:
        """The hint, its line numbers those of text starting ``offset`` lines further on."""
        return self.hint.format(began=self.began + offset) if self.began else self.hint


def _glued(prev: Token | None, tok: Token) -> None:
    """A keyword the lexer matched as the start of a longer word (``untill``, ``untilFz``):
    a keyword is a whole word, so say so at the word instead of parsing the rest of it as
    the next token (:class:`LayoutError`)."""
    if (prev is None or tok.line != prev.end_line or tok.column != prev.end_column
            or not (str(tok)[:1].isalnum() or str(tok)[:1] == "_")):
        return
    key = _keyword(prev.type)
    if key is None:
        return
    word = str(prev) + str(tok)
    words = sorted(w for w in (_keyword(t.name) for t in parser().terminals) if w)
    guess = did_you_mean(word, words, cutoff=0.8)  # closer than a name's: it is glued
    if guess:
        raise LayoutError(f"unknown keyword '{word}'{guess}",
                          prev.line or 1, prev.column or 1,
                          hint="a keyword is a whole word")
    raise LayoutError(f"'{word}': the keyword '{key}' runs into '{tok}'; write a space "
                      f"between them ('{key} {tok}')", prev.line or 1, prev.column or 1,
                      hint="a keyword is a whole word")


class _Layout:
    """Post-lexer: ``_NL`` tokens -> ``_INDENT`` / ``_DEDENT`` by the next line's indentation."""

    always_accept = ("_NL",)

    def process(self, stream: Iterator[Token]) -> Iterator[Token]:
        levels = [0]
        starts = [0]  # the line each level's block began at
        opened: dict[tuple[int, int], int] = {}  # (depth, width) -> blocks opened so far
        last: Token | None = None
        for tok in stream:
            _glued(last, tok)
            last = tok
            if tok.type != "_NL":
                yield tok
                continue
            yield tok
            head, _, seg = tok.value.rpartition("\n")
            indent = seg[:len(seg) - len(seg.lstrip(" \t"))]
            line = (tok.line or 1) + head.count("\n") + 1
            if "\t" in indent:
                raise LayoutError("a tab in the indentation: .task files indent with spaces",
                                  line, indent.index("\t") + 1,
                                  hint="replace the tab with spaces (the formatter uses 4)")
            if seg.lstrip(" ").startswith("#"):
                continue  # a comment on the last line of the file: no code follows
            width = len(indent)
            if width > levels[-1]:
                levels.append(width)
                starts.append(line)
                opened[len(levels), width] = opened.get((len(levels), width), 0) + 1
                yield Token.new_borrow_pos("_INDENT", indent, tok)
                continue
            if width not in levels:
                valid = " or ".join(str(n) for n in levels)
                hint, began = "indent every line of a block by the same amount", None
                depth = len(levels)
                if levels[-2] < width < levels[-1] and opened.get((depth, width)) and \
                        opened[depth, levels[-1]] == 1:
                    # This line is indented as the other blocks of its depth, and the block's
                    # first line as no other: that line is the one too deep, which only
                    # this line shows.
                    hint = (f"the block began at line {{began}}, indented by {levels[-1]}: "
                            f"if that line is too deep, indent it by {width} as this one; "
                            f"every line of a block is indented alike")
                    began = starts[-1]
                raise LayoutError(f"bad indentation: this line is indented by {width} spaces, "
                                  f"which matches no open block; indent it by {valid}",
                                  line, width + 1, hint=hint, began=began)
            while width < levels[-1]:
                levels.pop()
                starts.pop()
                yield Token.new_borrow_pos("_DEDENT", indent, tok)
        while len(levels) > 1:
            levels.pop()
            yield Token("_DEDENT", "", 0, last.line if last else 1, 1)


def parser_spec() -> ParserSpec:
    """How the .task parser is built: LALR, contextual lexer, the layout postlexer."""
    package = resources.files("dsl")
    texts = tuple(package.joinpath(name).read_text(encoding="utf-8")
                  for name in ("task.lark", "expressions.lark"))
    options: dict[str, object] = {"parser": "lalr", "postlex": _Layout(),
                                  "propagate_positions": True, "maybe_placeholders": True}
    return ParserSpec("task", texts, options,
                      lambda: Lark.open_from_package("dsl", "task.lark", ("",), **options))


@functools.cache
def parser() -> Lark:
    """The compiled .task parser, made on first use from the cache folder's tables, which
    are built and stored there the first time (:mod:`dsl.parser_cache`)."""
    return cached_parser(parser_spec())


# --- readable errors -------------------------------------------------------------------------

_READABLE = {
    "NAME": "a name",
    "NUMBER": "a number",
    "UNIT": "a unit",
    "PER_UNIT": "a unit",
    "STRING": "a text in double quotes",
    "VERSION": "a version such as v1",
    "MINUS": "'-'",
    "expressions__CMP_OP": "a comparison (< <= > >= == !=)",
    "_NL": "the end of the line",
    "_INDENT": "an indented block",
    "_DEDENT": "the end of the block",
    "$END": "the end of the file",
}

# Words from other languages (or from the YAML syntax), with what to write instead.
_INSTEAD = {
    "velocity": "a velocity is written 'move OUT at -8 mm/s'",
    "position": "a position is written 'move OUT to 25 mm' ('by' for a relative move)",
    "initial": "the initial state is written 'start STATE'",
    "goto": "a transition is written 'until CONDITION -> STATE'",
    "when": "a transition is written 'until CONDITION -> STATE'",
    "description": "a description is the text in quotes after the name: "
                   "'state NAME \"text\":' or 'task NAME v1 \"text\"'",
    "frames": "each frame is one line: 'frame NAME = scene REF' or 'frame NAME = robot REF'",
    "chains": "each chain is a block: 'chain NAME: o1 -> f1 -> f2 -> o2'",
    "states": "each state is a block: 'state NAME \"description\":'",
    "uncertainties": "each uncertainty is one line: 'uncertain NAME uniform(-3 mm, 3 mm)'",
    # The old YAML keys of quantity fields (dsl.fields.Q.renamed): 'max_force' -> 'force'.
    **{old: f"'{old}' is an old YAML key; {q.what} is written '{q.key} ...'"
       for model in (RobotSpec, Limits, SensorSpec, m.Defaults)
       for _, q in quantity_fields(model) for old in q.renamed},
}

_FOREIGN = {
    "=": "'=' is not an operator here; write '==' to test equality",
    "&": "write 'and' to join conditions",
    "|": "write 'or' to join conditions",
    "!": "write 'not' to negate a condition",
}

_EXPR_TOKENS = {"expressions__CMP_OP", "expressions__PLUS", "expressions__STAR",
                "expressions__SLASH", "_expressions__AND", "_expressions__OR", "_ARROW"}

_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def _keyword(name: str) -> str | None:
    """The keyword a terminal stands for, if it is one (``FLANGE`` -> ``flange``)."""
    term = next((t for t in parser().terminals if t.name == name), None)
    if term is None or term.pattern.type != "str":
        return None
    value = str(term.pattern.value)
    return value if _WORD.match(value) else None


def _literal(name: str) -> str:
    if name in _READABLE:
        return _READABLE[name]
    term = next((t for t in parser().terminals if t.name == name), None)
    if term is not None and term.pattern.type == "str":
        return f"'{term.pattern.value}'"
    return name.lower()


def _expected(names: set[str]) -> str:
    return ", ".join(sorted({_literal(n) for n in names}))


def _context(lines: list[str], line: int) -> str:
    """Where a line sits: 'state \\'approach\\'', 'the robot block' or 'the task file'."""
    text = lines[line - 1] if 0 < line <= len(lines) else ""
    width = len(text) - len(text.lstrip(" "))
    for above in reversed(lines[:line - 1]):
        bare = above.strip()
        if not bare or bare.startswith("#") or len(above) - len(above.lstrip(" ")) >= width:
            continue
        words = bare.replace(":", " ").split()
        if words[0] in ("state", "chain") and len(words) > 1:
            return f"{words[0]} '{words[1]}'"
        return f"the {words[0]} block"
    return "the task file"


def _unknown_word(tok: Token, expected: set[str], lines: list[str]) -> Diagnostic | None:
    words = sorted(w for w in (_keyword(n) for n in expected) if w)
    if not words or any(n in expected for n in ("NAME", "STRING")):
        return None
    word = str(tok)
    # The token may be a part of the word (a unit's letters, 'control' of 'control_period'):
    # the message names the word as written.
    line = lines[tok.line - 1] if tok.line and 0 < tok.line <= len(lines) else ""
    whole = _IDENT.match(line, (tok.column or 1) - 1)
    if whole is not None and whole.group(0).startswith(word):
        word = whole.group(0)
    pos = SourcePos("", tok.line or 1, tok.column or 1)
    where = _context(lines, tok.line or 1)
    hint = _INSTEAD.get(word, "")
    before = line[:(tok.column or 1) - 1].rstrip()
    if not hint and before.endswith(",") and where.startswith("state "):
        # 'hold x, y' / 'free psi, phi': a comma starts a new statement in a state
        hint = ("a comma starts another statement; the names of one statement are "
                "separated by spaces: 'hold x y', 'free psi phi'")
    return Diagnostic(f"unknown keyword '{word}' in {where}{did_you_mean(word, words)}; "
                      f"expected one of {', '.join(words)}", pos, hint=hint)


def _missing_arrow(tok: Token, lines: list[str]) -> Diagnostic | None:
    """``until Fz > 3 N done`` / ``timeout 2 s failed``: only the ``->`` is missing."""
    line = lines[tok.line - 1] if tok.line and 0 < tok.line <= len(lines) else ""
    code = line.split("#", 1)[0]
    words = code.split()
    if len(words) < 3 or words[0] not in ("until", "timeout") or "->" in code:
        return None
    name = words[-1]
    if not _WORD.match(name) or code.rstrip().rfind(name) + 1 != tok.column:
        return None
    form = "until CONDITION -> STATE" if words[0] == "until" else "timeout TIME -> STATE"
    return Diagnostic(f"'->' is missing before '{name}': this must be written '{form}'",
                      SourcePos("", tok.line or 1, tok.column or 1))


def _at_line_end(tok: Token, expected: set[str], lines: list[str]) -> Diagnostic:
    pos = SourcePos("", tok.line or 1, tok.column or 1)
    words = lines[pos.line - 1].split() if 0 < pos.line <= len(lines) else []
    first = words[0].rstrip(":;,") if words else ""
    if "_COLON" in expected:
        return Diagnostic("missing ':' at the end of the line: a block header ends with ':'",
                          pos)
    if "_ARROW" in expected and first in ("until", "timeout"):
        form = "until CONDITION -> STATE" if first == "until" else "timeout TIME -> STATE"
        return Diagnostic(f"'->' is missing: this must be written '{form}'", pos)
    code = lines[pos.line - 1].split("#", 1)[0] if 0 < pos.line <= len(lines) else ""
    if "NAME" in expected and first in ("until", "timeout", "run") \
            and code.rstrip().endswith("->"):
        # the YAML reader's words for 'Fy > 3 N ->' (dsl.expression_parser), just after
        # the arrow (a comment's own position would be the _NL token's)
        return Diagnostic("the line ends after '->'; name the state to go to",
                          SourcePos("", pos.line, len(code.rstrip()) + 1))
    code_words = code.split()
    if len(code_words) == 3 and first == "move" and code_words[2] in _MOVE_VALUES:
        output, verb = code_words[1], code_words[2]
        return Diagnostic(f"the line ends early: 'move {output} {verb}' needs "
                          f"{_MOVE_VALUES[verb]}", pos)
    return Diagnostic(f"the line ends early; expected {_expected(expected)}", pos)


# What ``move OUT at|to|by`` is followed by, for a line that ends there.
_MOVE_VALUES = {
    "at": "a velocity, such as 'at -40 mm/s' ('-10 deg/s' for an angle)",
    "to": "a position, such as 'to 25 mm' ('10 deg' for an angle)",
    "by": "a distance to move by, such as 'by -5 mm' ('3 deg' for an angle)",
}

_CMP = ("<", ">", "<=", ">=", "==", "!=")
_MOVE_AT = re.compile(r"\s*move\s+\w+\s+at\b")
_FIRST_CMP = re.compile(r"(<=|>=|==|!=|<|>)")


def _indented_line(tok: Token, lines: list[str]) -> SourcePos:
    """Where an unexpected ``_INDENT`` is: the first code line after its ``_NL`` (the token
    itself sits at the end of the line before)."""
    for n in range(tok.line or 1, len(lines)):  # lines[n] is line n + 1
        code = lines[n].split("#", 1)[0]
        if code.strip():
            return SourcePos("", n + 1, len(code) - len(code.lstrip(" ")) + 1)
    return SourcePos("", tok.line or 1, tok.column or 1)


_TOO_DEEP = ("unexpected indentation: a line goes deeper than the line above it only under "
             "a header that ends with ':'")
_INDENT_LIKE = "indent this line like the line above it"


def _width(code: str) -> int:
    return len(code) - len(code.lstrip(" "))


def _code_lines(lines: list[str]) -> list[tuple[int, str]]:
    """(line number, code) of every line with code on it, comments cut."""
    out = []
    for n, text in enumerate(lines, start=1):
        code = text.split("#", 1)[0].rstrip()
        if code.strip():
            out.append((n, code))
    return out


def _indent_hint(deeper: SourcePos, lines: list[str]) -> str:
    """The hint of an unexpected indentation at ``deeper`` in the whole file ``lines``.
    When the line above is the first of its block and is indented unlike the first lines
    of the file's other blocks under headers as deep, while this line is indented like
    them, the block was begun too shallow: that fix is named too."""
    code = _code_lines(lines)
    at = next((i for i, (n, _) in enumerate(code) if n == deeper.line), None)
    if at is None or at < 2 or not code[at - 2][1].endswith(":"):
        return _INDENT_LIKE
    header, first = _width(code[at - 2][1]), _width(code[at - 1][1])
    usual = {_width(code[i + 1][1]) for i in range(len(code) - 1)
             if i != at - 2 and code[i][1].endswith(":") and _width(code[i][1]) == header}
    if deeper.col - 1 not in usual or first in usual:
        return _INDENT_LIKE
    return (f"{_INDENT_LIKE}; or, if line {code[at - 1][0]} (the block's first line, indented "
            f"by {first}) is the one too shallow, indent it by {deeper.col - 1} as this one "
            f"and the first lines of the other blocks")


def _chained_comparison(tok: Token, lines: list[str]) -> Diagnostic | None:
    """``until 3 N < Fz < 10 N -> S``: a second comparison after the first one."""
    line = lines[tok.line - 1] if tok.line and 0 < tok.line <= len(lines) else ""
    col = (tok.column or 1) - 1
    head = re.match(r"\s*(until|fail_if)\s+", line)
    if head is None:
        return None
    left = line[head.end():col]
    first = _FIRST_CMP.search(left)
    if first is None:
        return None
    a, op1, b = left[:first.start()].strip(), first.group(0), left[first.end():].strip()
    c = line[col + len(str(tok)):].split("->", 1)[0].split("#", 1)[0].strip()
    written = f"{a} {op1} {b} and {b} {tok} {c}" if a and b and c else "A < X and X < B"
    return Diagnostic("comparisons cannot be chained: join two comparisons with 'and'",
                      SourcePos("", tok.line or 1, tok.column or 1),
                      hint=f"write '{written}'")


def _unclosed(text: str) -> int | None:
    """The 1-based column of the last '(' of ``text`` that no ')' closes, if any."""
    opened: list[int] = []
    for i, ch in enumerate(text):
        if ch == "(":
            opened.append(i + 1)
        elif ch == ")" and opened:
            opened.pop()
    return opened[-1] if opened else None


def _explain(e: UnexpectedInput, text: str, lines: list[str]) -> Diagnostic:
    line, col = max(e.line, 1), max(e.column, 1)
    pos = SourcePos("", line, col)
    if isinstance(e, UnexpectedCharacters):
        at = e.pos_in_stream or 0
        ch = text[at:at + 1]
        if ch == '"':
            return Diagnostic("unterminated text: the '\"' here is not closed on its line", pos,
                              hint="a text in double quotes ends on the line it starts on")
        if ch in _FOREIGN:
            return Diagnostic(_FOREIGN[ch], pos)
        sign = non_ascii_sign(text, at)  # 5 µm, 90°; s^−1 at the sign past the '^'
        if sign is not None:
            return Diagnostic(sign.message, SourcePos("", line, col + sign.offset - at),
                              hint=sign.hint)
        return Diagnostic(f"unexpected character {ch!r}; expected {_expected(set(e.allowed))}",
                          pos)
    if not isinstance(e, UnexpectedToken):  # pragma: no cover - lark raises no other kind
        return Diagnostic("cannot read this line", pos)
    tok, expected = e.token, set(e.expected)
    at = tok.start_pos or 0
    if str(tok) == ">" and text[at - 1:at] == "-":
        return Diagnostic("the condition ends after an operator: something must follow it "
                          "before '->'", SourcePos("", line, max(col - 1, 1)))
    if "_RPAR" in expected and tok.type in ("_ARROW", "_NL", "_COLON"):
        opened = _unclosed(lines[line - 1][:col - 1]) if line <= len(lines) else None
        if opened is not None:
            return Diagnostic("'(' is never closed", SourcePos("", line, opened),
                              hint="unbalanced parentheses: add the missing ')'")
    if (str(tok) == "=" and text[at - 1:at] == "=" and line <= len(lines)
            and lines[line - 1].lstrip().startswith("store ")):  # store top_z == z
        return Diagnostic("a store keeps a value with one '=': 'store NAME = EXPRESSION' "
                          "('==' compares, in a condition)", SourcePos("", line, col - 1))
    if tok.type == "_EQ" and expected & _EXPR_TOKENS:
        return Diagnostic(_FOREIGN["="], pos)
    if tok.type == "_INDENT":
        return Diagnostic(_TOO_DEEP, _indented_line(tok, lines), hint=_INDENT_LIKE)
    if str(tok) in _CMP:
        chained = _chained_comparison(tok, lines)
        if chained is not None:
            return chained
    if tok.type == "_GAIN" and _MOVE_AT.match(lines[line - 1] if line <= len(lines) else ""):
        return Diagnostic("a velocity move takes no gain: 'move OUT at V' commands the "
                          "velocity itself", pos,
                          hint="a gain belongs to 'move OUT to P', 'move OUT by D', 'hold', "
                               "'force' and 'compliant'; remove 'gain ...' here")
    if "_INDENT" in expected:
        return Diagnostic("expected an indented block under the line ending with ':'", pos)
    if tok.type == "$END":
        return Diagnostic(f"the file ends early; expected {_expected(expected)}",
                          SourcePos("", len(lines) or 1, 1))
    if tok.type in ("_NL", "_DEDENT"):
        return _at_line_end(tok, expected, lines)
    arrow = _missing_arrow(tok, lines)
    if arrow is not None:
        return arrow
    unknown = _unknown_word(tok, expected, lines) if _WORD.match(str(tok)) else None
    if unknown is not None:
        return unknown
    if "_COLON" in expected and tok.type in ("NAME", "STRING", "_COMMA", "_SEMI"):
        return Diagnostic(f"unexpected {str(tok)!r}; expected {_expected(expected)}", pos,
                          hint="a block header ends with ':'")
    return Diagnostic(f"unexpected {str(tok)!r}; expected {_expected(expected)}", pos)


def _first_error(text: str, lines: list[str], offset: int = 0) -> Diagnostic | None:
    """The first error of ``text``, which starts ``offset`` lines into the file (its
    position is shifted by the caller; a line a hint names, here)."""
    try:
        parser().parse(text)
    except LayoutError as e:
        return Diagnostic(e.message, SourcePos("", e.line, e.col), hint=e.hint_at(offset))
    except UnexpectedInput as e:
        return _explain(e, text, lines)
    return None


def _blocks(lines: list[str]) -> list[tuple[int, int]]:
    """(first, end) line indices of each top-level block: a line at column 1 and its body."""
    starts = [i for i, ln in enumerate(lines)
              if ln[:1] not in ("", " ", "\t", "#") and ln.strip()]
    return list(zip(starts, [*starts[1:], len(lines)][:len(starts)], strict=True))


def _with_file(d: Diagnostic, filename: str) -> Diagnostic:
    assert d.pos is not None
    return Diagnostic(d.message, SourcePos(filename, d.pos.line, d.pos.col), hint=d.hint)


def parse_tree(text: str, filename: str) -> Tree[Token]:
    """Parse ``.task`` text. Raises TaskFileError with the first error of each bad block."""
    if not text.endswith("\n"):
        text += "\n"
    lines = text.split("\n")
    whole: LayoutError | None = None
    try:
        return parser().parse(text)
    except LayoutError as e:
        whole = e  # its hint knows the other blocks' indentation, a block alone does not
    except UnexpectedInput:
        pass
    found: list[Diagnostic] = []
    for first, end in _blocks(lines):
        # The block alone, its positions shifted back into the file afterwards: padding it
        # with the file's other lines would make this loop quadratic in the file's length.
        d = _first_error("\n".join(lines[first:end]) + "\n", lines[first:end], first)
        if d is not None and d.pos is not None:
            at = SourcePos("", d.pos.line + first, d.pos.col)
            d = dataclasses.replace(d, pos=at)
            if d.message == _TOO_DEEP:  # the other blocks show which line is at fault
                d = dataclasses.replace(d, hint=_indent_hint(at, lines))
            line = at.line
            if whole is not None and (whole.line, whole.message) == (line, d.message):
                d = dataclasses.replace(d, hint=whole.hint_at(0))
        if d is not None and d not in found:
            found.append(d)
    if not found:
        # The blocks parse one by one but not together (a header in the wrong place):
        # report the whole file's first error.
        d = _first_error(text, lines)
        assert d is not None
        found.append(d)
    raise TaskFileError([_with_file(d, filename) for d in found])
