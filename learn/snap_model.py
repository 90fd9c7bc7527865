"""The learned snap model as data: window layout, mu, Sigma, the threshold c; versioned JSON.

A window holds ``samples`` samples per channel (force along output z, then moment about psi,
as the runtime sees them: the filtered ``f_Fz`` and ``f_Mpsi``), ``spacing_s`` apart; the
newest sample is the last one, and the true snap sits at sample ``snap_index``. Each
channel's offset is removed first: the weighted average of its own samples with the weights
``offset_weights`` (one per sample, summing to 1). The vector is the channels' samples
concatenated, so its length ``n`` is ``2 * samples``.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dsl.json_files import JsonFileError, read_json
from dsl.versioned import VersionedFileError, check_versioned
from learn.errors import ModelError

SNAP_MODEL_FORMAT = "snapfit-snap-model"
SNAP_MODEL_VERSION = 1
COV_KINDS = ("diag", "band", "full")

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class WindowLayout:
    """Where the window's samples are: see the module docstring. The default (9 samples per
    channel 2 ms apart, the snap at the 7th: 12 ms before it, 4 ms after) was picked on the
    training sweep alone, fitted on half its seeds and tested on the other half
    (docs/learning.md)."""

    channels: tuple[str, ...] = ("f_Fz", "f_Mpsi")
    samples: int = 9
    spacing_s: float = 0.002
    snap_index: int = 6
    offset_weights: tuple[float, ...] = ()

    @property
    def n(self) -> int:
        """Length of the window vector (all channels)."""
        return len(self.channels) * self.samples

    @property
    def after_snap_s(self) -> float:
        """How long after the snap the window's newest sample is [s]: the least latency."""
        return (self.samples - 1 - self.snap_index) * self.spacing_s

    def weights(self) -> FloatArray:
        return np.asarray(self.offset_weights, dtype=float)


def default_offset_weights(samples: int, snap_index: int) -> tuple[float, ...]:
    """The samples up to the snap weigh 1, those after it 1/4 (normalised to sum 1): the offset
    is the level the signal had before the dip, mostly, so the dip itself stays in the vector."""
    w = np.where(np.arange(samples) <= snap_index, 1.0, 0.25)
    return tuple(float(v) for v in w / w.sum())


def remove_offset(channel_samples: FloatArray, weights: FloatArray) -> FloatArray:
    """Each row (one channel's samples) minus its weighted average."""
    return channel_samples - (channel_samples @ weights)[..., None]


@dataclass(frozen=True)
class SnapModel:
    """The Gaussian of offset-free snap windows and the threshold on its distance."""

    layout: WindowLayout
    mu: FloatArray
    sigma: FloatArray
    cov: str
    c: float
    p: float
    provenance: dict[str, Any] = field(default_factory=dict)

    def sigma_inverse(self) -> FloatArray:
        return np.asarray(np.linalg.inv(self.sigma), dtype=float)

    def to_json(self) -> dict[str, Any]:
        lay = self.layout
        return {
            "format": SNAP_MODEL_FORMAT,
            "version": SNAP_MODEL_VERSION,
            "window": {"channels": list(lay.channels), "samples": lay.samples,
                       "spacing_s": lay.spacing_s, "snap_index": lay.snap_index,
                       "offset_weights": list(lay.offset_weights)},
            "cov": self.cov,
            "mu": [float(v) for v in self.mu],
            "sigma": [[float(v) for v in row] for row in self.sigma],
            "p": self.p,
            "c": self.c,
            "c_squared": self.c * self.c,
            "provenance": self.provenance,
        }

    def save(self, path: Path) -> None:
        path.write_text(json.dumps(self.to_json(), indent=1) + "\n", encoding="utf-8")

    @staticmethod
    def from_json(data: Any, where: str = "model") -> SnapModel:
        """Validate and build; a :class:`ModelError` names what is wrong."""
        def bad(reason: str) -> ModelError:
            return ModelError(where, reason)

        try:
            data = check_versioned(data, SNAP_MODEL_FORMAT, SNAP_MODEL_VERSION, "a snap model",
                                   "assembly-run learn snap")
        except VersionedFileError as e:
            raise bad(e.reason) from None
        try:
            w = data["window"]
            layout = WindowLayout(channels=tuple(str(c) for c in w["channels"]),
                                  samples=int(w["samples"]), spacing_s=float(w["spacing_s"]),
                                  snap_index=int(w["snap_index"]),
                                  offset_weights=tuple(float(v) for v in w["offset_weights"]))
            mu = np.asarray(data["mu"], dtype=float)
            sigma = np.asarray(data["sigma"], dtype=float)
            cov, c, p = str(data["cov"]), float(data["c"]), float(data["p"])
            provenance = dict(data.get("provenance", {}))
        except (KeyError, TypeError, ValueError) as e:
            raise bad(f"malformed snap model ({type(e).__name__}: {e})") from e
        n = layout.n
        if layout.samples < 2 or not 0 <= layout.snap_index < layout.samples:
            raise bad(f"window of {layout.samples} samples with the snap at {layout.snap_index}")
        if not 0 < layout.spacing_s < math.inf or len(layout.offset_weights) != layout.samples:
            raise bad("window spacing must be positive and finite, and offset_weights one "
                      "per sample")
        if mu.shape != (n,) or sigma.shape != (n, n):
            raise bad(f"mu has shape {mu.shape} and sigma {sigma.shape}; the window needs "
                      f"({n},) and ({n}, {n})")
        if cov not in COV_KINDS:
            raise bad(f"cov {cov!r} is none of {', '.join(COV_KINDS)}")
        if not (math.isfinite(c) and c > 0) or not np.all(np.isfinite(sigma)):
            raise bad("c must be positive and sigma finite")
        try:
            np.linalg.cholesky(sigma)
        except np.linalg.LinAlgError as e:
            raise bad("sigma is not positive definite") from e
        return SnapModel(layout=layout, mu=mu, sigma=sigma, cov=cov, c=c, p=p,
                         provenance=provenance)

    @staticmethod
    def load(path: Path) -> SnapModel:
        try:
            data = read_json(path)
        except OSError as e:
            raise ModelError(str(path), f"cannot read the snap model ({e.strerror})") from e
        except JsonFileError as e:
            raise ModelError(str(path), str(e)) from e
        return SnapModel.from_json(data, str(path))
