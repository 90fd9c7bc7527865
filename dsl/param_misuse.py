"""A parameter declared with the wrong unit for its uses: one error, not one per use.

``param contact_gain = 1 mm/s`` used as the force gain of 26 states gave 26 identical
complaints at the uses and none at the declaration. :func:`collapsed` keeps the first use's
error as it is (the message says what that use needs), names the declaration's line in its
hint, and drops the later uses of the same parameter with the same mismatch.

The uses are recognised by the :class:`~dsl.errors.WrongDims` that every reader gives a
quantity of the wrong dimension (``dsl.yaml.reader.dims_problem``), whose ``written`` is a
declared parameter: a bare parameter, no expression.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

from dsl.errors import Diagnostic
from dsl.model import Param


def _order(d: Diagnostic) -> tuple[int, int, int]:
    return (0, d.pos.line, d.pos.col) if d.pos is not None else (1, 0, 0)


def collapsed(diags: list[Diagnostic], params: Mapping[str, Param]) -> list[Diagnostic]:
    """``diags`` with the wrong-dimension uses of each parameter reported once, at its
    first use (file order), with a hint naming the declaration's line."""
    uses: dict[tuple[str, str], list[Diagnostic]] = {}
    for d in sorted(diags, key=_order):
        key = _misuse(d, params)
        if key is not None:
            uses.setdefault(key, []).append(d)
    if not uses:
        return diags
    out = []
    for d in diags:
        key = _misuse(d, params)
        if key is None:
            out.append(d)
        elif uses[key][0] is d:
            out.append(dataclasses.replace(d, hint=_hint(key, params[key[0]], len(uses[key]),
                                                         d.hint)))
    return out


def _misuse(d: Diagnostic, params: Mapping[str, Param]) -> tuple[str, str] | None:
    """(parameter, its dimension in words) when ``d`` is a bare parameter's wrong dimension."""
    wrong = d.wrong_dims
    return (wrong.written, wrong.got) if wrong is not None and wrong.written in params else None


def _hint(key: tuple[str, str], param: Param, n_uses: int, hint: str) -> str:
    name, got = key
    where = f" at line {param.pos.line}" if param.pos is not None else ""
    text = f"'{name}' is declared{where} as {got} ('{param.text}'): fix the declaration"
    if n_uses > 1:
        text += f"; its {n_uses - 1} other use(s) with the same mismatch are not repeated"
    return f"{hint}; {text}" if hint else text
