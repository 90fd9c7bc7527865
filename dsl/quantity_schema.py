"""The JSON Schema of a quantity string: a number and a unit of a dimension, or an
expression of parameters.

A quantity is written ``"60 N"``, ``"8 mm/s"``, ``"0.5 deg/s/(N m)"``; the schema gives
each dimension a ``pattern`` of the unit spellings the reader takes for it, built from the
units table (``dsl.units.UNITS``), so that an editor flags ``force: 60 kg`` as it flags a
misspelt key. The pattern of a dimension is long: it is written once, under ``$defs``
(:func:`unit_defs`), and a field refers to it. ``dsl.schema`` builds the task's schema
with these.
"""

from __future__ import annotations

import re
from functools import cache
from typing import Any

from dsl.units import DIMENSIONLESS, UNITS, Dims, dims_words, div, mul

# A number as the readers take it; the symbols of the units (dsl.units.UNITS) and their
# products, powers and quotients; a name (of a parameter, a state, an element).
NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
# Longest symbols first, so that "mm" is tried before "m"; a symbol ends at a non-letter.
_SYMBOL = "|".join(sorted(map(re.escape, UNITS), key=len, reverse=True))
UNIT_TOKEN = rf"\s*(?:(?:{_SYMBOL})(?![A-Za-z])|1|\^\s*-?\d+|[*/()])"
NAME = r"[A-Za-z_][A-Za-z0-9_]*"


@cache
def _symbols(dims: Dims) -> str:
    return "|".join(sorted((re.escape(u) for u, (_, d) in UNITS.items() if d == dims),
                           key=len, reverse=True))


_BASE = sorted({d for _, d in UNITS.values()})


@cache
def _product(dims: Dims) -> tuple[str, ...]:
    """Spellings of ``dims`` as one symbol or a product of two (``N``, ``N m``, ``N*m``)."""
    out = [f"(?:{_symbols(dims)})(?![A-Za-z])"] if _symbols(dims) else []
    out += [rf"(?:{_symbols(a)})(?:\s*\*\s*|\s+)(?:{_symbols(b)})(?![A-Za-z])"
            for a in _BASE for b in _BASE if mul(a, b) == dims]
    return tuple(out)


def _divisor(dims: Dims) -> str | None:
    """A symbol of ``dims``, or a product of two in parentheses: ``s``, ``(N m)``."""
    single = _symbols(dims)
    products = _product(dims)[1 if single else 0:]
    alts = ([f"(?:{single})(?![A-Za-z])"] if single else []) + (
        [rf"\(\s*(?:{'|'.join(products)})\s*\)"] if products else [])
    return f"(?:{'|'.join(alts)})" if alts else None


@cache
def unit_pattern(dims: Dims) -> str:
    """A regex of the unit spellings of ``dims``: a symbol or a product of two, divided
    by at most two symbols (the last may be a product in parentheses): ``N``, ``N m``,
    ``mm/s/N``, ``deg/s/(N m)``, ``1/s``, ``/s``. Rarer spellings the reader takes
    (powers, longer chains) are not in it, so an editor may flag them."""
    products = {mul(a, b) for a in _BASE for b in [*_BASE, DIMENSIONLESS]}
    divisors = {d: f for d in products if (f := _divisor(d)) is not None}
    alts = [*_product(dims)]
    for a in products:
        numerator = "|".join(_product(a))
        for b, fb in divisors.items():
            if numerator and div(a, b) == dims:
                alts.append(rf"(?:{numerator})\s*/\s*{fb}")
            for c, fc in divisors.items():
                if numerator and _symbols(b) and div(div(a, b), c) == dims:
                    alts.append(rf"(?:{numerator})\s*/\s*(?:{_symbols(b)})\s*/\s*{fc}")
    alts += [rf"(?:1\s*)?/\s*{fb}" for b, fb in divisors.items()
             if div(DIMENSIONLESS, b) == dims]
    return "|".join(f"(?:{a})" for a in alts)


# A parameter expression (dsl.params): starts with a name (`push_force`, `-speed`,
# `(a + b)`), or joins a name to a quantity with + - * (`2 * speed`, `f + 5 N`). Its
# dimension is checked by the reader, not by the schema.
PARAM_EXPR = {"type": "string",
              "pattern": rf"^\s*[-(\s]*{NAME}|[-+*]\s*\(?\s*{NAME}",
              "description": "an expression of parameters, e.g. 'push_force + 5 N'"}


def quantity_schema(dims: Dims | None, what: str = "") -> dict[str, Any]:
    """A quantity string: a number and a unit of ``dims`` (None: the output's dimension),
    or an expression of parameters."""
    plain = _plain_quantity(dims, what)
    return {"description": plain.pop("description"), "anyOf": [plain, PARAM_EXPR]}


def _plain_quantity(dims: Dims | None, what: str = "") -> dict[str, Any]:
    if dims == DIMENSIONLESS:
        return {"description": f"{what}a plain number",
                "anyOf": [{"type": "number"},
                          {"type": "string", "pattern": rf"^\s*{NUMBER}\s*$"}]}
    if dims is None:
        return {"type": "string", "pattern": rf"^\s*{NUMBER}(?:{UNIT_TOKEN})+\s*$",
                "description": f"{what}a quantity with a unit, in the unit of the output it "
                               "acts on"}
    # The pattern of a dimension is long: it is written once, under $defs (dsl.schema.task_schema).
    return {"$ref": f"#/$defs/{_def_name(dims)}",
            "description": f"{what}a quantity with a unit, {dims_words(dims)}"}


def _def_name(dims: Dims) -> str:
    return "quantity_" + "_".join(str(e).replace("-", "m") for e in dims)


def unit_defs(schema: Any) -> dict[str, Any]:
    """The ``$defs`` entry of every dimension a ``$ref`` in ``schema`` names."""
    refs: set[str] = set()

    def walk(node: Any) -> None:
        if isinstance(node, dict):
            ref = node.get("$ref", "")
            if isinstance(ref, str) and ref.startswith("#/$defs/quantity_"):
                refs.add(ref.rsplit("/", 1)[1])
            for v in node.values():
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)

    walk(schema)
    out = {}
    for name in sorted(refs):
        e = [int(x.replace("m", "-")) for x in name.removeprefix("quantity_").split("_")]
        dims = (e[0], e[1], e[2], e[3])
        out[name] = {"type": "string",
                     "pattern": rf"^\s*{NUMBER}\s*(?:{unit_pattern(dims)})\s*$"}
    return out
