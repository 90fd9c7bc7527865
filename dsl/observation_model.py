"""The learned observation model of task elements, as data: versioned JSON, no pickle.

For each task element the model holds the two features the label is computed from (a
statistic, ``mean`` or ``std``, of one sensed channel over the element's series: a force, a
moment or the measured height), the
standardisation of those two features, one Gaussian per cluster (label) in the standardised
space, the ground-truth transition model ``P(next_state | initial_state)`` and the label model
``P(label | initial_state, next_state)`` (counted from the leave-one-out predictions, so a
label the classifier gets wrong is in it), with the leave-one-out confusion matrix.

:func:`classify` labels a recorded series (the smallest Mahalanobis distance), and
:func:`predict` / :func:`update_belief` are the belief arithmetic the designer and the
runtime share. Pure numpy; the fitting is in :mod:`learn.observation` and the document is
docs/observation.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from dsl.contact_states import state_key
from dsl.errors import SnapfitError
from dsl.goal_check import Count, GoalCheck, Real
from dsl.json_files import non_finite
from dsl.model_file_words import plain_words
from dsl.name_suggestions import unknown as unknown_name
from dsl.observation_tallies import tally_problem
from dsl.versioned import VersionedFileError, read_versioned

OBSERVATION_MODEL_FORMAT: Literal["snapfit.observation_model"] = "snapfit.observation_model"
OBSERVATION_MODEL_VERSION: Literal[1] = 1
STATISTICS = ("mean", "std")

FloatArray = NDArray[np.float64]
Belief = dict[str, float]
Probability = Annotated[float, Field(strict=True, ge=0.0)]
"""A belief's value: a number >= 0 (not a boolean; the designer normalises the sum)."""


class ObservationModelError(SnapfitError):
    """``path``: the model file (or ``<model>``); ``reason``: what is wrong, in words."""

    def __init__(self, path: str, reason: str) -> None:
        super().__init__(f"{path}: {reason}")
        self.path = path
        self.reason = reason


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class Feature(_Frozen):
    """One candidate feature: ``stat`` (mean or std, in the channel's SI unit) of ``channel``."""

    channel: str
    stat: Literal["mean", "std"]

    @property
    def name(self) -> str:
        return f"{self.stat}({self.channel})"


class Cluster(_Frozen):
    """One label's Gaussian in the standardised feature space (dimensionless)."""

    label: str
    mean: tuple[Real, Real]
    cov: tuple[tuple[Real, Real], tuple[Real, Real]]
    members: Count
    majority_next_state: str


class TransitionRow(_Frozen):
    """One ground-truth transition of an element with its trial count and the leave-one-out
    predicted labels of those trials (``label_counts``, label -> count)."""

    initial_state: str
    next_state: str
    trials: Annotated[int, Field(strict=True, ge=1)]
    label_counts: dict[str, Count]
    majority_label: str


class ElementObservation(_Frozen):
    """Everything learned about one element; see the module docstring."""

    features: tuple[Feature, Feature]
    feature_scores: dict[str, Real]
    """The selection criterion of every candidate pair, ``"f1 + f2"`` -> score (see docs)."""
    criterion: str
    center: tuple[Real, Real]
    """Standardisation: the features' means over the element's trials (SI)."""
    scale: tuple[Real, Real]
    """Standardisation: the features' standard deviations (SI; 1 where a feature is constant)."""
    clusters: tuple[Cluster, ...] = Field(min_length=1)
    distinction_rate: Annotated[float, Field(strict=True, ge=0.0, le=1.0)]
    distinction_by_k: dict[str, Real]
    transitions: tuple[TransitionRow, ...] = Field(min_length=1)
    confusion_labels: tuple[str, ...]
    confusion: tuple[tuple[Count, ...], ...]
    """Leave-one-out confusion: row = the trial's cluster, column = the predicted label."""
    loocv_accuracy: Annotated[float, Field(strict=True, ge=0.0, le=1.0)]

    @model_validator(mode="after")
    def _consistent(self) -> ElementObservation:
        labels = [c.label for c in self.clusters]
        if len(set(labels)) != len(labels):
            raise ValueError(f"duplicate cluster labels {labels}")
        if tuple(labels) != self.confusion_labels:
            raise ValueError("confusion_labels must be the clusters' labels in order")
        if len(self.confusion) != len(labels) or any(len(r) != len(labels)
                                                      for r in self.confusion):
            raise ValueError(f"confusion must be {len(labels)} x {len(labels)}")
        for row in self.transitions:
            unknown = set(row.label_counts) - set(labels)
            if unknown:
                raise ValueError(f"transition {row.initial_state}->{row.next_state} counts "
                                 f"unknown labels {sorted(unknown)}")
        if any(s <= 0 or not math.isfinite(s) for s in self.scale):
            raise ValueError("scale must be positive and finite")
        return self

    @property
    def labels(self) -> tuple[str, ...]:
        return self.confusion_labels

    @property
    def initial_states(self) -> frozenset[str]:
        return frozenset(r.initial_state for r in self.transitions)


class ObservationModel(_Frozen):
    """The versioned document (``format``, ``version``) written by ``learn observation``."""

    format: Literal["snapfit.observation_model"] = OBSERVATION_MODEL_FORMAT
    version: Literal[1] = OBSERVATION_MODEL_VERSION
    task: str
    channels: tuple[str, ...]
    sample_period_s: Annotated[float, Field(strict=True, gt=0)]
    goal: str
    initial_belief: dict[str, Probability]
    """The measured initial concept (state -> probability; empty when the dataset had none).
    Its states are ones the model names (:attr:`states`); it need not sum to 1 (the designer
    normalises it), but a belief that is not empty holds some mass."""
    elements: dict[str, ElementObservation] = Field(min_length=1)
    provenance: dict[str, str | int | float]
    goal_check: GoalCheck | None = None
    """The sensed test of the goal (``dsl.goal_check``); a model learned before it had
    none, and its tree's verdict is then its leaf's."""

    @property
    def states(self) -> list[str]:
        """Every contact state the model names (its trials' starts and ends, and the goal),
        in :func:`state_key` order: a state outside them is one the model knows nothing of.
        Those no trial started from (``aborted``, a state without a recipe) are dead ends
        the designer counts as lost, and the router's belief drops."""
        named = {self.goal}
        for el in self.elements.values():
            named |= {s for r in el.transitions for s in (r.initial_state, r.next_state)}
        return sorted(named, key=state_key)

    def element(self, name: str) -> ElementObservation:
        try:
            return self.elements[name]
        except KeyError:
            raise ObservationModelError(
                "<model>", f"no element {name!r} (it has {sorted(self.elements)})") from None

    def save(self, path: Path) -> None:
        """Write the model as JSON; ``path`` must not exist (nothing is overwritten)."""
        with path.open("x", encoding="utf-8") as f:
            f.write(self.model_dump_json(indent=1) + "\n")


# The file as the reader's messages name it, and the command that writes one.
_WHAT = "an observation model"
_REMAKE = "assembly-run learn observation"


def load(path: Path) -> ObservationModel:
    """Read a model written by :meth:`ObservationModel.save`; every defect is an
    :class:`ObservationModelError` naming the file and, for a bad value, its key path."""
    try:
        data = read_versioned(path, OBSERVATION_MODEL_FORMAT, OBSERVATION_MODEL_VERSION,
                              _WHAT, _REMAKE)
    except VersionedFileError as e:
        raise ObservationModelError(str(path), e.reason) from None
    problem = non_finite(data)  # pydantic takes NaN and Infinity as floats
    if problem is not None:
        raise ObservationModelError(str(path), problem)
    try:
        model = ObservationModel.model_validate(data)
    except ValidationError as e:
        raise ObservationModelError(str(path), plain_words(e, ObservationModel, _WHAT,
                                                           _REMAKE)) from None
    problem = _unusable(model)
    if problem is not None:
        raise ObservationModelError(str(path), problem)
    return model


def _unusable(model: ObservationModel) -> str | None:
    """What keeps a well-formed model from classifying or planning (``key.path: why``), or
    None: a feature of a channel the model does not record, a covariance that is not
    symmetric positive definite (the Mahalanobis distance solves with it; a singular one
    failed the run, after check passed), label counts that are not one per trial of their
    transition, an initial belief on a state the model does not name (the designer counted
    it lost, silently) or with no mass, a goal no trial reached (no tree can plan for it),
    tallies that disagree with the figures they repeat (:mod:`dsl.observation_tallies`).
    (Every number is finite: :func:`load` refused a
    NaN or an infinity before, and the element's own validator a scale that is not > 0.)"""
    problem = belief_problem(model, model.initial_belief, "initial_belief")
    if problem is not None:
        return problem
    if not any(r.next_state == model.goal for e in model.elements.values()
               for r in e.transitions):
        # check passed such a model (goal "abc"), and the tree's run then failed
        return (f"goal: no trial reached {model.goal!r}; a tree needs trials that end in it "
                "(prepare from states nearer the goal, or with a longer step)")
    for name, el in model.elements.items():
        for i, f in enumerate(el.features):
            if f.channel not in model.channels:
                return (f"elements.{name}.features.{i}.channel: {f.channel!r} is not one of "
                        f"the model's channels ({', '.join(model.channels)})")
        for j, c in enumerate(el.clusters):
            cov = np.asarray(c.cov, dtype=float)
            where = f"elements.{name}.clusters.{j}"
            if not np.allclose(cov, cov.T, rtol=1e-9, atol=0.0):
                return f"{where}.cov: not symmetric"
            try:
                np.linalg.cholesky(cov)
            except np.linalg.LinAlgError:
                return f"{where}.cov: not positive definite (a Mahalanobis distance needs one)"
        for j, row in enumerate(el.transitions):
            counted = sum(row.label_counts.values())
            if counted != row.trials:
                return (f"elements.{name}.transitions.{j}.label_counts: count {counted} "
                        f"labels for {row.trials} trials (each trial's left-out label is "
                        "counted once: they must sum to trials)")
        problem = tally_problem(name, el)
        if problem is not None:
            return problem
    return None


def belief_problem(model: ObservationModel, belief: Belief, key: str) -> str | None:
    """What is wrong with ``belief`` over the states of ``model`` (``key``: its key path,
    ``initial_belief``), or None: a state the model does not name (:attr:`~ObservationModel.
    states`: a misspelt ``S44`` for ``S4``, whose mass the designer counted as lost and the
    router dropped, silently), or, when not empty, no mass at all. A state it names that no
    trial started from is a dead end the designer reports; and the sum need not be 1 (the
    designer normalises it)."""
    known = model.states
    for state in belief:
        if state not in known:
            return (f"{key}.{state}: " + unknown_name(
                "state", state, known, "the states the model names (its trials' starts and "
                "ends, and the goal)"))
    if belief and sum(belief.values()) <= 0:
        return (f"{key}: every probability is 0; give the states their probabilities (the "
                "designer normalises the sum), or {} for no initial concept")
    return None


def feature_values(element: ElementObservation, series: dict[str, FloatArray]) -> FloatArray:
    """The element's two features of one recorded outcome (SI), from its channels' series."""
    return np.array([statistic(f, series) for f in element.features])


def statistic(feature: Feature, series: dict[str, FloatArray]) -> float:
    """``feature.stat`` of ``series[feature.channel]`` (the population std, ddof 0)."""
    try:
        x = np.asarray(series[feature.channel], dtype=float)
    except KeyError:
        raise ObservationModelError("<series>", f"no channel {feature.channel!r}") from None
    if x.size == 0 or not np.all(np.isfinite(x)):
        raise ObservationModelError("<series>", f"channel {feature.channel!r} is empty or "
                                    "not finite")
    return float(np.mean(x)) if feature.stat == "mean" else float(np.std(x))


SAMPLE_EPS_S = 1e-9
"""Slack on the element's entry and end times when picking its ticks [s]."""


def element_samples(time_s: FloatArray, values: FloatArray, t_start_s: float,
                    t_end_s: float, decimate: int) -> FloatArray:
    """One channel of an element's sensed series, the one rule the preparatory trials
    record it by and the runtime classifies it by: the control ticks from the element's
    entry (``t_start_s``) to the tick whose signals ended it (``t_end_s``, recorded under
    the next state: the executor enters it within that tick), every ``decimate``-th one
    counted back from the end, so the last sample is the one a stop fired on."""
    ticks = (time_s >= t_start_s - SAMPLE_EPS_S) & (time_s <= t_end_s + SAMPLE_EPS_S)
    return np.asarray(values[ticks][::-decimate][::-1], dtype=float)


def standardised(element: ElementObservation, values: FloatArray) -> FloatArray:
    return (values - np.asarray(element.center)) / np.asarray(element.scale)


def mahalanobis_distances(element: ElementObservation, z: FloatArray) -> FloatArray:
    """sqrt((z - mu)' Sigma^-1 (z - mu)) to each cluster, ``z`` standardised."""
    out = np.empty(len(element.clusters))
    for j, c in enumerate(element.clusters):
        d = z - np.asarray(c.mean)
        out[j] = math.sqrt(max(float(d @ np.linalg.solve(np.asarray(c.cov), d)), 0.0))
    return out


@dataclass(frozen=True)
class Observation:
    """One classified outcome: its ``label``, its two ``features`` (name -> SI value) and its
    Mahalanobis ``distances`` to every cluster (label -> standardised units): what a trace
    records, and how unlike every cluster the outcome was (a large least distance says the
    outcome is none the model knows)."""

    label: str
    features: dict[str, float]
    distances: dict[str, float]


def observe(model: ObservationModel, element_name: str,
            series: dict[str, FloatArray]) -> Observation:
    """Classify one outcome of ``element_name`` (see :func:`classify`), with its features."""
    element = model.element(element_name)
    values = feature_values(element, series)
    d = mahalanobis_distances(element, standardised(element, values))
    return Observation(element.clusters[int(np.argmin(d))].label,
                       {f.name: float(v) for f, v in zip(element.features, values, strict=True)},
                       {c.label: float(x) for c, x in zip(element.clusters, d, strict=True)})


def classify(model: ObservationModel, element_name: str,
             series: dict[str, FloatArray]) -> str:
    """The label of one outcome of ``element_name``: the cluster nearest in Mahalanobis
    distance to its standardised features."""
    return observe(model, element_name, series).label


def label_probabilities(row: TransitionRow, labels: tuple[str, ...],
                        smoothing: float = 0.0) -> dict[str, float]:
    """P(label | this transition) from the leave-one-out counts; ``smoothing`` adds that
    pseudo-count to every label (so that no label is impossible, for belief tracking)."""
    total = row.trials + smoothing * len(labels)
    return {lab: (row.label_counts.get(lab, 0) + smoothing) / total for lab in labels}


def next_state_probabilities(element: ElementObservation, initial: str) -> dict[str, float]:
    """P(next_state | initial) of the element, counted over its trials."""
    rows = [r for r in element.transitions if r.initial_state == initial]
    n = sum(r.trials for r in rows)
    return {r.next_state: r.trials / n for r in rows}


def label_given_state(element: ElementObservation,
                      smoothing: float = 0.0) -> dict[str, dict[str, float]]:
    """``P(label | initial state)`` of the element, ``sum_n P(n | s) P(label | s, n)``: the
    confusion table of a belief update that does not follow the peg to its next state
    (:func:`update_belief` does)."""
    out: dict[str, dict[str, float]] = {}
    for s in sorted(element.initial_states, key=state_key):
        p_next = next_state_probabilities(element, s)
        cell = out.setdefault(s, dict.fromkeys(element.labels, 0.0))
        for row in element.transitions:
            if row.initial_state == s:
                for lab, p in label_probabilities(row, element.labels, smoothing).items():
                    cell[lab] += p_next[row.next_state] * p
    return out


def predict(element: ElementObservation, belief: Belief, smoothing: float = 0.0,
            absorbing: str | None = None) -> dict[str, tuple[float, Belief]]:
    """For each label: its probability after applying the element from ``belief``, and the
    posterior belief over the next state given it. Labels of probability 0 are left out.
    Every state with mass must be one the element was tried from (else ObservationModelError),
    but for ``absorbing`` (the goal: a peg in the hole stays in): where no trials started
    there it stays put, and shows each label alike (nothing says what it would look like)."""
    unknown = sorted(s for s, p in belief.items()
                     if p > 0 and s not in element.initial_states and s != absorbing)
    if unknown:
        raise ObservationModelError("<model>", f"no trials from {unknown}")
    joint: dict[str, dict[str, float]] = {lab: {} for lab in element.labels}
    for row in element.transitions:
        b = belief.get(row.initial_state, 0.0)
        if b <= 0:
            continue
        n_from = sum(r.trials for r in element.transitions
                     if r.initial_state == row.initial_state)
        p_next = row.trials / n_from
        for lab, p_lab in label_probabilities(row, element.labels, smoothing).items():
            if p_lab > 0:
                cell = joint[lab]
                cell[row.next_state] = cell.get(row.next_state, 0.0) + b * p_next * p_lab
    if absorbing is not None and absorbing not in element.initial_states:
        stay = belief.get(absorbing, 0.0) / len(element.labels)
        for lab in element.labels if stay > 0 else ():
            joint[lab][absorbing] = joint[lab].get(absorbing, 0.0) + stay
    out: dict[str, tuple[float, Belief]] = {}
    for lab, cell in joint.items():
        p = sum(cell.values())
        if p > 0:
            out[lab] = (p, {s: v / p for s, v in sorted(cell.items())})
    return out


def update_belief(element: ElementObservation, belief: Belief, label: str,
                  smoothing: float = 0.0, absorbing: str | None = None) -> Belief:
    """The belief over the next state after the element ran from ``belief`` and its outcome
    was classified as ``label``; empty if the label cannot happen (with ``smoothing`` 0)."""
    got = predict(element, belief, smoothing, absorbing).get(label)
    return got[1] if got is not None else {}
