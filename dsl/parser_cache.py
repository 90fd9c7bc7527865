"""Lark's LALR tables built once per machine and kept as JSON in the cache folder.

Lark builds a grammar's LALR(1) tables each time a process makes its parser: ~0.18 s for
the ``.task`` grammar and ~0.08 s for the expressions', a third of what ``assembly-run
check`` costs on a warm start. Lark can cache them itself (``cache=True``), but as a
pickle in the shared temporary folder, and snapfit loads no pickle. So the tables are
kept here as JSON: :meth:`lark.Lark.memo_serialize`, the data Lark's own ``save`` pickles,
with its tuples and its non-text dictionary keys tagged so JSON keeps them.

A cache file is named after the sha256 of everything the tables depend on (the grammar
texts, the options, the Lark version and this module's format), so a changed grammar or
an upgraded Lark gets new tables and never stale ones. Any file that cannot be read back
is rebuilt, and a cache that cannot be written is skipped: the parser is the same either
way, only the start is slower. Writes are atomic (a temporary file, then a rename), so
parallel sweep workers never read half a file.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import lark
from lark import Lark
from lark.grammar import Rule
from lark.lexer import TerminalDef

from dsl.cache import cache_dir

FORMAT = 1
_PAIRS = "__pairs__"
_TUPLE = "__tuple__"
# Options that are objects rather than data: given again when the tables are loaded
# (``postlex``), or used only while the grammar is read (``import_paths``).
_NOT_STORED = ("postlex", "import_paths")


class _Untaggable(ValueError):
    """The tables hold a value this module's JSON tags cannot carry: no cache file."""


def encode(value: Any) -> Any:
    """``value`` as JSON data: a tuple as ``{"__tuple__": [...]}``, a dictionary with a
    key that is not text as ``{"__pairs__": [[key, value], ...]}``."""
    if isinstance(value, tuple):
        return {_TUPLE: [encode(v) for v in value]}
    if isinstance(value, list):
        return [encode(v) for v in value]
    if isinstance(value, dict):
        if all(isinstance(k, str) for k in value):
            if _PAIRS in value or _TUPLE in value:
                raise _Untaggable(f"a dictionary with the key {_PAIRS!r} or {_TUPLE!r}")
            return {k: encode(v) for k, v in value.items()}
        return {_PAIRS: [[encode(k), encode(v)] for k, v in value.items()]}
    if value is None or isinstance(value, (str, int, float, bool)):
        return value
    raise _Untaggable(f"a {type(value).__name__}")


def decode(value: Any) -> Any:
    """The inverse of :func:`encode`."""
    if isinstance(value, list):
        return [decode(v) for v in value]
    if isinstance(value, dict):
        if set(value) == {_TUPLE}:
            return tuple(decode(v) for v in value[_TUPLE])
        if set(value) == {_PAIRS}:
            return {decode(k): decode(v) for k, v in value[_PAIRS]}
        return {k: decode(v) for k, v in value.items()}
    return value


def tables_key(grammar_texts: Sequence[str], options: dict[str, Any]) -> str:
    """The sha256 of what the tables depend on: the grammars, the options (names and
    values) and the terminals a postlexer asks the lexer to keep."""
    h = hashlib.sha256()
    postlex = options.get("postlex")
    for part in (str(FORMAT), lark.__version__, *grammar_texts,
                 repr(sorted((k, repr(v)) for k, v in options.items() if k not in _NOT_STORED)),
                 repr(sorted(getattr(postlex, "always_accept", ())))):
        h.update(part.encode("utf-8"))
        h.update(b"\0")
    return h.hexdigest()


def stored(parser: Lark) -> dict[str, Any]:
    """A built parser's tables as JSON data."""
    data, memo = parser.memo_serialize([TerminalDef, Rule])
    data["options"] = {k: v for k, v in data["options"].items() if k not in _NOT_STORED}
    return {"format": FORMAT, "data": encode(data), "memo": encode(memo)}


def restored(doc: Any, postlex: Any = None) -> Lark:
    """The parser of :func:`stored`'s data; raises on anything else."""
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise ValueError("not a parser-tables file of this format")
    extra = {"postlex": postlex} if postlex is not None else {}
    return Lark._load_from_dict(decode(doc["data"]), decode(doc["memo"]), **extra)


@dataclass(frozen=True)
class ParserSpec:
    """How a parser is built: its cache name, every grammar text it reads (the main file
    and its imports), the options it passes to Lark (``postlex`` is given again when the
    tables are loaded) and the function that builds it."""

    name: str
    grammar_texts: tuple[str, ...]
    options: dict[str, Any]
    build: Callable[[], Lark]


def cached_parser(spec: ParserSpec) -> Lark:
    """The parser ``spec.build`` makes, from the cache when its tables are there."""
    key = tables_key(spec.grammar_texts, spec.options)[:20]
    path = cache_dir() / f"parser-{spec.name}-{key}.json"
    try:
        with open(path, encoding="utf-8") as f:
            return restored(json.load(f), spec.options.get("postlex"))
    except Exception:  # missing, unreadable or foreign (any error of Lark's loader): rebuild
        pass
    parser = spec.build()
    try:
        text = json.dumps(stored(parser), separators=(",", ":"))
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".parser-{spec.name}-", suffix=".tmp")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(text)
            os.replace(tmp, path)
        except BaseException:
            os.unlink(tmp)
            raise
    except (OSError, _Untaggable):
        pass  # no cache: the next start builds the tables again
    return parser
