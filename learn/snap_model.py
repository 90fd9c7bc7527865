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

from dsl.json_files import JsonFileError, non_finite, read_json_file
from dsl.name_suggestions import first_unknown_key
from dsl.versioned import VersionedFileError, check_versioned
from learn.chi2 import detection_probability, threshold_agrees
from learn.errors import ModelError
from learn.provenance import record_problem

SNAP_MODEL_FORMAT = "snapfit-snap-model"
SNAP_MODEL_VERSION = 1
COV_KINDS = ("diag", "band", "full")
MODEL_KEYS = ("format", "version", "window", "cov", "mu", "sigma", "p", "c", "c_squared",
              "provenance")
"""The keys of a model file, as :meth:`SnapModel.to_json` writes them; no other is read."""
WINDOW_KEYS = ("channels", "samples", "spacing_s", "snap_index", "offset_weights")
"""The keys of its ``window``."""
PROVENANCE_KEYS = ("sweep", "seeds", "snaps", "label", "task", "task_file", "task_sha256",
                   "task_model_sha256")
"""The keys of its ``provenance`` (what it was learned from; each may be absent: ``task``,
the name of the task the sweep ran, ``task_file``, the file it read it from,
``task_sha256``, the sha256 of its text, and ``task_model_sha256``, of the task as read, are
absent in older models: :mod:`learn.provenance` compares them with a task's)."""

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
        """Validate and build; a :class:`ModelError` names what is wrong (``key.path: why``,
        see :func:`_read`)."""
        try:
            data = check_versioned(data, SNAP_MODEL_FORMAT, SNAP_MODEL_VERSION, "a snap model",
                                   "assembly-run learn snap")
            return _read(data)
        except VersionedFileError as e:
            raise ModelError(where, e.reason) from None
        except _Refused as e:
            raise ModelError(where, str(e)) from None

    @staticmethod
    def load(path: Path) -> SnapModel:
        try:
            data = read_json_file(path, "a snap model")
        except JsonFileError as e:
            raise ModelError(str(path), str(e)) from None
        return SnapModel.from_json(data, str(path))


# How far from 1 the offset weights may sum (float noise of a JSON round trip).
_WEIGHT_SUM_TOLERANCE = 1e-6
# How far from symmetric sigma may be, as a share of its largest entry (float noise).
_SYMMETRY_TOLERANCE = 1e-9
# How far the stored c may be from the threshold of p, relative (float noise of the solve).
THRESHOLD_TOLERANCE = 1e-9


class _Refused(ValueError):
    """Why the document is no usable snap model: ``key.path: what is wrong``."""


def _number(value: Any, key: str) -> float:
    """``value`` as a float if it is a finite JSON number (a boolean is none)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise _Refused(f"{key}: {json.dumps(value)[:40]} is not a number")
    try:
        x = float(value)
    except OverflowError:  # an integer of hundreds of digits
        raise _Refused(f"{key}: an integer of {len(str(abs(value)))} digits is not a finite "
                       "number (a float holds at most about 1.8e308)") from None
    if not math.isfinite(x):
        raise _Refused(f"{key}: {json.dumps(x)} is not a finite number")
    return x


def _whole(value: Any, key: str) -> int:
    """``value`` if it is a JSON integer (not a boolean, not 9.5)."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise _Refused(f"{key}: {json.dumps(value)[:40]} is not a whole number")
    return value


def _numbers(value: Any, key: str, count: int) -> FloatArray:
    """A list of ``count`` finite numbers."""
    if not isinstance(value, list):
        raise _Refused(f"{key}: {json.dumps(value)[:40]} is not a list of {count} numbers")
    if len(value) != count:
        raise _Refused(f"{key}: has shape ({len(value)},); the window needs ({count},)")
    return np.array([_number(v, f"{key}.{i}") for i, v in enumerate(value)], dtype=float)


def _field(data: dict[str, Any], key: str, path: str = "") -> Any:
    try:
        return data[key]
    except KeyError:
        raise _Refused(f"{path}{key}: missing (assembly-run learn snap writes it)") from None


def _layout(w: Any) -> WindowLayout:
    """The ``window`` object: channels, samples (>= 2), spacing_s (> 0, finite),
    snap_index (a sample), offset_weights (one per sample, >= 0, summing to 1)."""
    if not isinstance(w, dict):
        raise _Refused(f"window: must be an object ({', '.join(WINDOW_KEYS)})")
    _refuse_unknown_key(w, WINDOW_KEYS, "window", "the window")
    channels = _field(w, "channels", "window.")
    if (not isinstance(channels, list) or not channels
            or not all(isinstance(c, str) for c in channels)):
        raise _Refused("window.channels: must be a list of trace column names "
                       "(such as \"f_Fz\", \"f_Mpsi\")")
    twice = next((c for i, c in enumerate(channels) if c in channels[:i]), None)
    if twice is not None:  # the window would watch one signal twice: it never fired
        raise _Refused(f"window.channels: {twice!r} is given twice; each channel once")
    samples = _whole(_field(w, "samples", "window."), "window.samples")
    snap_index = _whole(_field(w, "snap_index", "window."), "window.snap_index")
    if samples < 2 or not 0 <= snap_index < samples:
        raise _Refused(f"window of {samples} samples with the snap at {snap_index}: a window "
                       "has at least 2 samples and its snap_index is one of them (0 to "
                       "samples - 1)")
    spacing = _number(_field(w, "spacing_s", "window."), "window.spacing_s")
    if spacing <= 0:
        raise _Refused(f"window.spacing_s: {spacing:g}; the spacing must be positive and "
                       "finite [s]")
    ws = _numbers(_field(w, "offset_weights", "window."), "window.offset_weights", samples)
    if np.any(ws < 0) or abs(float(ws.sum()) - 1.0) > _WEIGHT_SUM_TOLERANCE:
        raise _Refused(f"window.offset_weights: sum to {float(ws.sum()):.6g}; the offset is "
                       "their weighted average, so they must be >= 0 and sum to 1")
    return WindowLayout(channels=tuple(channels), samples=samples, spacing_s=spacing,
                        snap_index=snap_index, offset_weights=tuple(float(v) for v in ws))


def _refuse_unknown_key(data: dict[str, Any], keys: tuple[str, ...], where: str,
                        of: str) -> None:
    """A key none of ``keys`` (a hand edit, a misspelt key read as absent) is refused."""
    problem = first_unknown_key(data, keys, where, of)
    if problem is not None:
        raise _Refused(problem)


def _check_task(provenance: dict[str, Any]) -> None:
    """The task the model was learned on, as far as its provenance records it
    (:func:`learn.provenance.record_problem`)."""
    problem = record_problem(provenance, "provenance.")
    if problem is not None:
        raise _Refused(problem)


def _check_threshold(p: float, c: float, n: int) -> None:
    """``c`` must be the threshold of ``p`` (:func:`learn.chi2.threshold_for`): the run tests
    against ``c``, so a ``p`` edited alone claimed a detection probability the test has
    not. (The closed form needs an even ``n``; an odd one is not checked.)"""
    if n % 2 or threshold_agrees(p, c, n, THRESHOLD_TOLERANCE):
        return
    from learn.chi2 import threshold_for  # imports scipy: only to word the refusal

    raise _Refused(f"p: {p:.10g} disagrees with the stored threshold c = {c:.10g}, which is "
                   f"that of p = {detection_probability(c, n):.10g} (the chi-square closed "
                   f"form for n = {n}; p = {p:.10g} gives c = {threshold_for(p, n):.10g}). "
                   "The run tests against c: to keep the model's test, set p back; for the "
                   f"test of p = {p:.10g}, remake the model with `assembly-run learn snap "
                   f"--p {p:.10g}` (c and c_squared are computed from p)")


def _sigma(value: Any, n: int) -> FloatArray:
    """``sigma``: n x n finite numbers, symmetric and positive definite."""
    if not isinstance(value, list) or len(value) != n:
        got = len(value) if isinstance(value, list) else "no"
        raise _Refused(f"sigma: has shape ({got} rows); the window needs ({n}, {n})")
    rows = []
    for i, row in enumerate(value):
        if not isinstance(row, list) or len(row) != n:
            raise _Refused(f"sigma.{i}: not a row of {n} numbers; the window needs "
                           f"shape ({n}, {n})")
        rows.append([_number(v, f"sigma.{i}.{j}") for j, v in enumerate(row)])
    sigma = np.array(rows, dtype=float)
    asym = np.abs(sigma - sigma.T)
    if float(asym.max()) > _SYMMETRY_TOLERANCE * float(np.abs(sigma).max()):
        r, k = (int(x) for x in np.unravel_index(int(np.argmax(asym)), asym.shape))
        raise _Refused(f"sigma: not symmetric (sigma.{r}.{k} is {sigma[r, k]:.6g} but "
                       f"sigma.{k}.{r} is {sigma[k, r]:.6g}); a covariance matrix is")
    try:
        np.linalg.cholesky(sigma)
    except np.linalg.LinAlgError:
        raise _Refused("sigma: not positive definite (the distance inverts it)") from None
    return sigma


def _read(data: dict[str, Any]) -> SnapModel:
    """The model of a document of the current format and version; :class:`_Refused` at
    the first problem: a NaN or infinity anywhere, a value of the wrong type, ``mu`` and
    ``sigma`` that do not fit the window, a sigma that is not a symmetric positive
    definite matrix, ``c`` (the distance threshold) not positive, ``p`` not a probability
    in (0, 1) or not the one ``c`` is the threshold of, a ``c_squared`` that is not ``c``
    squared, ``cov`` of no known kind, ``diag`` with a number off sigma's diagonal, or a key
    of no model (named by its key path, with a did-you-mean)."""
    problem = non_finite(data)
    if problem is not None:
        raise _Refused(problem)
    _refuse_unknown_key(data, MODEL_KEYS, "", "a snap model")
    layout = _layout(_field(data, "window"))
    n = layout.n
    mu = _numbers(_field(data, "mu"), "mu", n)
    sigma = _sigma(_field(data, "sigma"), n)
    cov = _field(data, "cov")
    if cov not in COV_KINDS:
        raise _Refused(f"cov: {json.dumps(cov)[:40]} is none of {', '.join(COV_KINDS)}")
    off = sigma - np.diag(np.diag(sigma))
    if cov == "diag" and bool(np.any(off != 0.0)):
        r, k = (int(x) for x in np.unravel_index(int(np.argmax(np.abs(off))), off.shape))
        raise _Refused(f"cov: diag, but sigma.{r}.{k} is {sigma[r, k]:.6g} (a diagonal "
                       "covariance is 0 off its diagonal): the file says another fit than "
                       "its numbers; remake it with `assembly-run learn snap`")
    c = _number(_field(data, "c"), "c")
    if c <= 0:
        raise _Refused(f"c: {c:g}; the threshold on the distance must be positive and finite")
    p = _number(_field(data, "p"), "p")
    if not 0 < p < 1:
        raise _Refused(f"p: {p:g} is not a probability in (0, 1)")
    if "c_squared" in data:
        c2 = _number(data["c_squared"], "c_squared")
        if not math.isclose(c2, c * c, rel_tol=1e-9):
            raise _Refused(f"c_squared: {c2:g} is not c squared ({c * c:g}); the run tests "
                           "the distance against c: change c, and c_squared with it")
    _check_threshold(p, c, n)
    provenance = data.get("provenance", {})
    if not isinstance(provenance, dict):
        raise _Refused("provenance: must be an object (what the model was learned from)")
    _refuse_unknown_key(provenance, PROVENANCE_KEYS, "provenance", "the provenance")
    _check_task(provenance)
    return SnapModel(layout=layout, mu=mu, sigma=sigma, cov=str(cov), c=c, p=p,
                     provenance=provenance)
