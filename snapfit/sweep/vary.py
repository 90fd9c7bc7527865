"""``--vary NAME=RANGE``: override a declared uncertainty of the task's scene for one sweep.

RANGE is written as in a ``.task`` file: ``uniform(-10 mm, 10 mm)``, ``normal(0 mm, 2 mm)``
or a fixed value (``3 mm``). The quantities are read by ``dsl.units`` (the task files'
own units and dimensions), and the override is applied by building a modified task model
(``model_copy`` of the frozen model), never by editing a file. Only a declared uncertainty
can be overridden, with a quantity of its declared dimension: a sweep must not silently vary
something the task does not model.
"""

from __future__ import annotations

import re
from typing import Any, Literal

from pydantic import ValidationError

from dsl.errors import validation_words
from dsl.key_paths import key_path
from dsl.model import Task
from dsl.name_suggestions import did_you_mean
from dsl.scene_spec import Distribution
from dsl.units import UnitError, dims_words, format_quantity, parse_quantity
from snapfit.errors import UsageError

_CALL = re.compile(r"^\s*(?P<kind>[A-Za-z_]+)\s*\((?P<args>.*)\)\s*$", re.DOTALL)
_ARITY = {"uniform": ("low", "high"), "normal": ("mean", "std")}


class VaryError(UsageError):
    """A ``--vary`` names no declared uncertainty, or its range cannot be read."""


def parse_range(text: str, where: str) -> Distribution:
    """Read ``uniform(lo, hi)``, ``normal(mean, std)`` or a single quantity.

    ``where`` names the argument in messages (``--vary z_u``).
    """
    call = _CALL.match(text)
    try:
        if call is None:
            q = parse_quantity(text)
            return _distribution("fixed", (q.value_si,), q.dims, where, text)
        kind = call.group("kind")
        if kind not in _ARITY:
            raise VaryError(f"{where}: unknown distribution '{kind}'; write uniform(low, high), "
                            "normal(mean, std) or a fixed value such as '3 mm'")
        parts = call.group("args").split(",")
        if len(parts) != 2:
            raise VaryError(f"{where}: {kind} takes two quantities ({', '.join(_ARITY[kind])}), "
                            f"got {len(parts)}")
        qs = [parse_quantity(p) for p in parts]
    except UnitError as e:
        raise VaryError(f"{where}: {e} in {text.strip()!r}") from e
    if qs[0].dims != qs[1].dims:
        raise VaryError(f"{where}: the two values of {kind} must have one dimension; got "
                        f"{dims_words(qs[0].dims)} and {dims_words(qs[1].dims)}")
    return _distribution("uniform" if kind == "uniform" else "normal",
                         (qs[0].value_si, qs[1].value_si), qs[0].dims, where, text)


def _distribution(kind: Literal["uniform", "normal", "fixed"], params_si: tuple[float, ...],
                  dims: Any, where: str, text: str) -> Distribution:
    """The Distribution, or a VaryError in its model's words (a fixed value out of range
    included: it was a ValidationError past this function, exit 3)."""
    try:
        return Distribution(kind=kind, params_si=params_si, dims=dims)
    except ValidationError as e:
        reason = "; ".join(validation_words(err) for err in e.errors())
        raise VaryError(f"{where}: {reason} (got {text.strip()!r})") from e


def parse_vary(items: list[str], task: Task) -> dict[str, Distribution]:
    """``["z_u=uniform(-10 mm, 10 mm)", ...]`` (``--vary``) -> {name: distribution}, checked
    against the task's declared uncertainties (name and dimension)."""
    pairs = []
    for item in items:
        name, eq, text = item.partition("=")
        if not eq or not name.strip() or not text.strip():
            names = ", ".join(task.scene.uncertainties) or "(none)"
            raise VaryError(f"--vary {item!r}: write NAME=RANGE, e.g. "
                            f"z_u=\"uniform(-10 mm, 10 mm)\"; declared uncertainties: {names}")
        pairs.append((name.strip(), text.strip()))
    return vary_of(tuple(pairs), task)


def vary_where(name: str, manifest: str | None = None) -> str:
    """Where an override came from, as messages name it: ``--vary NAME`` on the command
    line, ``MANIFEST: vary.NAME`` for the one a sweep folder's ``sweep.json`` holds (its
    key path, :func:`dsl.key_paths.key_path`: ``vary['a b']``)."""
    if manifest is None:
        return f"--vary {name}"
    return f"{manifest}: {key_path('vary', name)}"


def vary_of(pairs: tuple[tuple[str, str], ...], task: Task,
            manifest: str | None = None) -> dict[str, Distribution]:
    """``(name, range text)`` pairs -> {name: distribution}, checked against the task's
    declared uncertainties (name and dimension). ``manifest``: the sweep.json the pairs
    were read from (``--resume``), which the messages then name instead of ``--vary``."""
    declared = task.scene.uncertainties
    names = ", ".join(declared) or "(none)"
    out: dict[str, Distribution] = {}
    for name, text in pairs:
        where = vary_where(name, manifest)
        if manifest is not None and name in declared and not text.strip():
            raise VaryError(f"{where}: no range; write one as --vary takes it, e.g. "
                            f"\"uniform(-10 mm, 10 mm)\", \"normal(0 mm, 2 mm)\" or \"3 mm\"")
        if name not in declared:
            raise VaryError(f"{where}: the task declares no uncertainty '{name}'"
                            f"{did_you_mean(name, list(declared))}; "
                            f"declared uncertainties: {names}")
        if name in out:
            raise VaryError(f"{where}: given twice")
        dist = parse_range(text, where)
        if dist.dims != declared[name].dims:
            raise VaryError(f"{where}: '{name}' is {dims_words(declared[name].dims)}, "
                            f"not {dims_words(dist.dims)} (got {text.strip()!r})")
        out[name] = dist
    return out


def apply_vary(task: Task, overrides: dict[str, Distribution]) -> Task:
    """The task with ``overrides`` in place of those declared uncertainties (a new model)."""
    if not overrides:
        return task
    scene = task.scene
    uncertainties = {k: overrides.get(k, d) for k, d in scene.uncertainties.items()}
    return task.model_copy(update={
        "scene": scene.model_copy(update={"uncertainties": uncertainties})})


def describe(dist: Distribution) -> str:
    """A distribution in task-file words (``uniform(-10 mm, 10 mm)``) for reports."""
    values = ", ".join(format_quantity(v, dist.dims) for v in dist.params_si)
    return values if dist.kind == "fixed" else f"{dist.kind}({values})"
