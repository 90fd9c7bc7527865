"""A learned model file's pydantic error, in the words of snapfit's other model readers.

The observation model is validated by pydantic, whose messages are its own ("Input should
be a valid integer"); the snap and approach readers say what is wrong and what would be
right (``mu.4: "a" is not a number``, ``profiles.y_search.edge: missing (...)``,
``settings.k_sigam: unknown key 'k_sigam' ...; the keys of the settings are ...``).
:func:`plain_words` says pydantic's first error so: the key path, the value written (a
number, word or boolean; a list or an object by its kind), what it must be instead.
"""

from __future__ import annotations

import json
import types
from typing import Annotated, Any, Union, get_args, get_origin

from pydantic import BaseModel, ValidationError

from dsl.errors import validation_words
from dsl.name_suggestions import unknown_key

# What a value of the wrong type must be, by pydantic's error type.
_KINDS = {
    "int_type": "a whole number", "int_parsing": "a whole number",
    "int_from_float": "a whole number",
    "float_type": "a number", "float_parsing": "a number",
    "string_type": "a string", "bool_type": "true or false", "bool_parsing": "true or false",
    "dict_type": "an object", "model_type": "an object", "model_attributes_type": "an object",
    "tuple_type": "a list", "list_type": "a list",
}
# A bound's comparison, by pydantic's error type: (its ctx key, the words of the value
# past it, the words of what it must be).
_BOUNDS = {
    "greater_than_equal": ("ge", "is less than", ">="),
    "greater_than": ("gt", "is not more than", ">"),
    "less_than_equal": ("le", "is more than", "<="),
    "less_than": ("lt", "is not less than", "<"),
}


def plain_words(error: ValidationError, model: type[BaseModel], what: str,
                remake: str) -> str:
    """``key.path: what is wrong; what it must be`` for the first error of validating a
    ``model`` document; ``what``: the document, with its article (``"an observation
    model"``), named as the owner of its top-level keys; ``remake``: the command that writes
    such a file, named for a missing key."""
    errors = error.errors()
    first = errors[0]
    loc, at = _walk(model, first["loc"])
    where = ".".join(str(p) for p in loc)
    kind = first["type"]
    got = first.get("input")
    ctx = first.get("ctx") or {}
    if kind == "extra_forbidden":
        owner = _walk(model, first["loc"][:-1])[1]
        keys = list(owner.model_fields) if _is_model(owner) else []
        parent = ".".join(str(p) for p in loc[:-1])
        return unknown_key(str(loc[-1]), keys, parent, parent or what)
    if kind == "missing":
        return _missing(loc, got, model, remake)
    if kind in _KINDS:
        # a union (str | int | float) is one error per member: the value is none of them
        kinds = [k for k in dict.fromkeys(_KINDS.get(e["type"], "") for e in errors
                                          if _walk(model, e["loc"])[0] == loc) if k]
        either = f"{', '.join(kinds[:-1])} or {kinds[-1]}" if len(kinds) > 1 else kinds[0]
        return f"{where}: {_shown(got)} is not {either}"
    if kind in _BOUNDS:
        key, past, must = _BOUNDS[kind]
        bound = _number(ctx[key])
        return f"{where}: {_shown(got)} {past} {bound}; it must be {must} {bound}"
    if kind in ("too_short", "too_long"):
        n = ctx.get("actual_length")
        if (length := _fixed_length(at)) is not None:
            return f"{where}: has {_items(n)}; it must have {_items(length)}"
        limit = ctx.get("min_length" if kind == "too_short" else "max_length")
        most = "least" if kind == "too_short" else "most"
        return f"{where}: has {_items(n)}; it must have at {most} {_items(limit)}"
    if kind == "literal_error":
        return f"{where}: {_shown(got)} is not {ctx.get('expected')}"
    return f"{where or '(the document)'}: {validation_words(first)}"


def _missing(loc: list[str | int], got: Any, model: type[BaseModel], remake: str) -> str:
    """A key not there, or a fixed-length list one item short (pydantic says the item
    at that index is missing)."""
    if loc and isinstance(loc[-1], int):
        length = _fixed_length(_walk(model, tuple(loc[:-1]))[1])
        return (f"{'.'.join(str(p) for p in loc[:-1])}: has {_items(len(got))}; it must "
                f"have {_items(length if length is not None else loc[-1] + 1)}")
    return f"{'.'.join(str(p) for p in loc)}: missing (`{remake}` writes it)"


def _walk(model: type[BaseModel], loc: tuple[str | int, ...]) -> tuple[list[str | int], Any]:
    """pydantic's error location as a key path (without the member names it puts in the
    location of a union's errors: ``provenance.dataset.str``), and the annotation there."""
    ann: Any = model
    path: list[str | int] = []
    for part in loc:
        ann = _unwrapped(ann)
        if _is_model(ann) and part in ann.model_fields:
            ann = ann.model_fields[str(part)].annotation
        elif _is_union(ann):
            members = {getattr(_unwrapped(a), "__name__", None): a for a in get_args(ann)}
            if part in members:  # the member tried, not a key of the file
                ann = members[part]
                continue
            ann = None
        elif get_origin(ann) is dict:
            ann = get_args(ann)[1]
        elif get_origin(ann) is tuple:
            args = get_args(ann)
            ann = (args[0] if len(args) == 2 and args[1] is Ellipsis else
                   args[part] if isinstance(part, int) and part < len(args) else None)
        else:
            ann = None
        path.append(part)
    return path, _unwrapped(ann)


def _fixed_length(ann: Any) -> int | None:
    """The length of a ``tuple[X, X]`` annotation (a mean, a covariance row), else None."""
    args = get_args(ann) if get_origin(ann) is tuple else ()
    return len(args) if args and Ellipsis not in args else None


def _unwrapped(ann: Any) -> Any:
    """``Annotated[X, ...]`` as X, ``X | None`` as X (pydantic names neither in a location)."""
    while True:
        if get_origin(ann) is Annotated:
            ann = get_args(ann)[0]
        elif _is_union(ann) and type(None) in get_args(ann) and len(get_args(ann)) == 2:
            ann = next(a for a in get_args(ann) if a is not type(None))
        else:
            return ann


def _is_union(ann: Any) -> bool:
    return get_origin(ann) in (Union, types.UnionType)


def _is_model(ann: Any) -> bool:
    return isinstance(ann, type) and issubclass(ann, BaseModel)


def _shown(value: Any) -> str:
    """The value as the message quotes it: JSON for a number, word, boolean or null, the
    kind of a list or an object."""
    if isinstance(value, list | tuple):
        return "a list"
    if isinstance(value, dict):
        return "an object"
    text = json.dumps(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _number(x: Any) -> str:
    return f"{x:g}" if isinstance(x, float) else str(x)


def _items(n: Any) -> str:
    return f"{n} item" if n == 1 else f"{n} items"


__all__ = ["plain_words"]
