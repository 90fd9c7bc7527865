"""``--vary NAME=RANGE``: override a declared uncertainty of the task's scene for one sweep.

RANGE is written as in a ``.task`` file: ``uniform(-10 mm, 10 mm)``, ``normal(0 mm, 2 mm)``,
``fixed(3 mm)``, or the fixed value alone (``3 mm``, as YAML writes it). The quantities
are read by ``dsl.units`` (the task files' own units and dimensions), and the override is
applied by building a modified task model (``model_copy`` of the frozen model), never by
editing a file. Only a declared uncertainty
can be overridden, with a quantity of its declared dimension: a sweep must not silently vary
something the task does not model.

A range that reaches more than :data:`FAR_BEYOND` times as far from the declared range's
centre as the declared range itself (``z_u=uniform(-50 mm, 50 mm)`` for a declared
``uniform(-5 mm, 5 mm)``: a slip of a digit or a unit, more often than a study) is run as
given, with a note on stderr first (:func:`far_beyond_notes`): a robustness study a little
beyond the declared ranges (the README's: twice as far) gets none.
"""

from __future__ import annotations

import math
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
_ARITY = {"uniform": ("low", "high"), "normal": ("mean", "std"), "fixed": ("value",)}

FAR_BEYOND = 5.0
"""An override reaching more than this many times the declared range's reach (both from
the declared centre) gets a note (module docstring)."""

NORMAL_REACH_STDS = 3.0
"""How far a normal distribution reaches, in standard deviations, for that comparison."""


class VaryError(UsageError):
    """A ``--vary`` names no declared uncertainty, or its range cannot be read."""


def parse_range(text: str, where: str) -> Distribution:
    """Read ``uniform(lo, hi)``, ``normal(mean, std)``, ``fixed(value)`` or a single quantity.

    ``where`` names the argument in messages (``--vary z_u``).
    """
    call = _CALL.match(text)
    if call is None and text.count("(") > text.count(")"):
        raise VaryError(f"{where}: {text.strip()!r} opens a '(' it does not close; write "
                        f"uniform(low, high), normal(mean, std) or fixed(value)")
    try:
        if call is None:  # a fixed value alone, as YAML writes it
            kind, parts = "fixed", [text]
        else:
            kind = call.group("kind")
            if kind not in _ARITY:
                raise VaryError(f"{where}: unknown distribution '{kind}'; write uniform(low, "
                                "high), normal(mean, std), fixed(value) or a fixed value such "
                                "as '3 mm'")
            parts = call.group("args").split(",")
            if len(parts) != len(_ARITY[kind]):
                count = "one quantity" if len(_ARITY[kind]) == 1 else "two quantities"
                raise VaryError(f"{where}: {kind} takes {count} ({', '.join(_ARITY[kind])}), "
                                f"got {len(parts)}")
        qs = [parse_quantity(p) for p in parts]
    except UnitError as e:
        raise VaryError(f"{where}: {e} in {text.strip()!r}") from e
    for q, part in zip(qs, parts, strict=True):
        _finite(q.value_si, part, where)
    if kind == "fixed":
        return _distribution("fixed", (qs[0].value_si,), qs[0].dims, where, text)
    if qs[0].dims != qs[1].dims:
        raise VaryError(f"{where}: the two values of {kind} must have one dimension; got "
                        f"{dims_words(qs[0].dims)} and {dims_words(qs[1].dims)}")
    return _distribution("uniform" if kind == "uniform" else "normal",
                         (qs[0].value_si, qs[1].value_si), qs[0].dims, where, text)


def _finite(value_si: float, text: str, where: str) -> None:
    """A VaryError naming the value as written when it is not finite (``1e400 mm`` is no
    number a run can use; the model's own words would show it in SI, as inf)."""
    if not math.isfinite(value_si):
        raise VaryError(f"{where}: {text.strip()!r} is not a finite quantity")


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


def _centre_si(dist: Distribution) -> float:
    """The middle of a distribution's values (SI): the mean, the middle of the interval."""
    if dist.kind == "uniform":
        return 0.5 * (dist.params_si[0] + dist.params_si[1])
    return dist.params_si[0]


def _reach_si(dist: Distribution, centre_si: float) -> float:
    """How far from ``centre_si`` a distribution's values go (SI): a uniform's farther end,
    a normal's mean and :data:`NORMAL_REACH_STDS` standard deviations, a fixed value."""
    if dist.kind == "uniform":
        return max(abs(dist.params_si[0] - centre_si), abs(dist.params_si[1] - centre_si))
    if dist.kind == "normal":
        return abs(dist.params_si[0] - centre_si) + NORMAL_REACH_STDS * dist.params_si[1]
    return abs(dist.params_si[0] - centre_si)


def far_beyond_notes(overrides: dict[str, Distribution], task: Task) -> list[str]:
    """A note for each override that reaches more than :data:`FAR_BEYOND` times as far
    from its declared range's centre as the declared range (none where the declared one is
    a fixed value: it reaches nowhere, so any study is beyond it)."""
    notes = []
    for name, dist in overrides.items():
        declared = task.scene.uncertainties[name]
        centre = _centre_si(declared)
        reach, limit = _reach_si(dist, centre), _reach_si(declared, centre)
        if limit > 0.0 and reach > FAR_BEYOND * limit:
            notes.append(
                f"note: --vary {name}: {describe(dist)} reaches "
                f"{format_quantity(reach, dist.dims)} from the declared range's centre, "
                f"{reach / limit:.0f} times as far as the declared {describe(declared)}; "
                "it runs as given (if that was not meant, check the unit and the digits)")
    return notes


def describe(dist: Distribution) -> str:
    """A distribution in task-file words (``uniform(-10 mm, 10 mm)``) for reports."""
    values = ", ".join(format_quantity(v, dist.dims) for v in dist.params_si)
    return values if dist.kind == "fixed" else f"{dist.kind}({values})"
