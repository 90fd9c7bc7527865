"""A key path of a JSON document, as a message names the key at fault.

A file snapfit wrote and is given back (a sweep's ``sweep.json``) is checked for hand edits,
and a refusal names the key: ``params.contact_force``, ``vary.z_u``, as the task files' key
paths are written (``states.approach.until[0]``, :func:`dsl.yaml.reader.join`). A JSON key
is any text, though: one that is not a plain word (a name as the task files write one) is
written ``params['a b']``, quoted, so that the message shows where the key ends (``'a b'``,
``'a.b'``; a quote or a backslash in it escaped, ``['it\\'s']``).
"""

from __future__ import annotations

import re

from dsl.quantity_schema import NAME

_WORD = re.compile(rf"{NAME}\Z")


def key_path(path: str, key: str | int) -> str:
    """``key_path("params", "push_force") == "params.push_force"``;
    ``key_path("params", "a b") == "params['a b']"``; ``key_path("seeds", 0) ==
    "seeds[0]"``; ``path`` empty: the key alone (``push_force``, ``['a b']``)."""
    if isinstance(key, int):
        return f"{path}[{key}]"
    if _WORD.match(key):
        return f"{path}.{key}" if path else key
    return f"{path}['{_quoted(key)}']"


def _quoted(key: str) -> str:
    """``key`` between single quotes as Python writes a text: a quote ``\\'``, a backslash
    ``\\\\``, a line end or another character that does not print as its escape (``\\n``)."""
    return "".join("\\'" if c == "'" else repr(c)[1:-1] for c in key)
