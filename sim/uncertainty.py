"""Sampling the declared uncertainties of an episode, reproducibly from one seed."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from sim.errors import SimError

DISTRIBUTIONS = ("fixed", "normal", "uniform")


def sample_uncertainties(
    specs: Mapping[str, tuple[str, tuple[float, ...]]], seed: int
) -> dict[str, float]:
    """Draw one value per named uncertainty.

    Each spec is ``("uniform", (lo, hi))``, ``("normal", (mean, std))`` or
    ``("fixed", (value,))``, in the quantity's SI unit. Values are drawn from
    ``numpy.random.default_rng(seed)`` in sorted-name order, so the same specs and seed
    give the same values whatever order the mapping lists them in.
    """
    rng = np.random.default_rng(seed)
    out: dict[str, float] = {}
    for name in sorted(specs):
        kind, args = specs[name]
        if kind == "uniform":
            lo, hi = _args(name, kind, args, 2)
            if hi < lo:
                raise SimError(f"uncertainty '{name}': uniform needs lo <= hi, got ({lo}, {hi})")
            out[name] = float(rng.uniform(lo, hi))
        elif kind == "normal":
            mean, std = _args(name, kind, args, 2)
            if std < 0.0:
                raise SimError(f"uncertainty '{name}': normal needs std >= 0, got {std}")
            out[name] = float(rng.normal(mean, std))
        elif kind == "fixed":
            (value,) = _args(name, kind, args, 1)
            out[name] = float(value)
        else:
            raise SimError(
                f"uncertainty '{name}': unknown distribution '{kind}'; "
                f"distributions are {', '.join(DISTRIBUTIONS)}"
            )
    return out


def _args(name: str, kind: str, args: tuple[float, ...], count: int) -> tuple[float, ...]:
    if len(args) != count:
        raise SimError(f"uncertainty '{name}': {kind} takes {count} parameter(s), got {len(args)}")
    return tuple(float(a) for a in args)
