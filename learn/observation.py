"""Fit the observation model of task elements to the preparatory trials (docs/observation.md).

Per element: the candidate features are the mean and the standard deviation of every channel
over the element's series; the pair of them that separates the trials' next states best
(the Fisher criterion ``trace(Sw^-1 Sb)`` on the standardised pair) is kept; Ward-linkage
hierarchical clustering (scikit-learn) groups the standardised trials, with the number of
clusters that maximises the *distinction rate*; each cluster gets a Gaussian, an outcome is
labelled by the nearest in Mahalanobis distance, and leave-one-out cross-validation measures
that classifier and counts ``P(label | transition)``.
"""

from __future__ import annotations

import itertools
from collections import Counter
from dataclasses import dataclass

import numpy as np

from dsl.contact_states import state_key
from dsl.observation_model import (
    STATISTICS,
    Cluster,
    ElementObservation,
    Feature,
    FloatArray,
    ObservationModel,
    TransitionRow,
    belief_problem,
)
from learn.errors import ModelError
from learn.goal_check import fit_goal_check
from learn.peg_dataset import Dataset, Trial

COVARIANCE_FLOOR = 1e-3
"""Added to each cluster covariance's diagonal (standardised units): a cluster of identical
simulated outcomes would otherwise have a singular covariance."""
OWN_COVARIANCE_MIN = 3
"""A cluster with fewer members than this uses the pooled within-cluster covariance."""
MAX_CLUSTERS = 30
DISTINCT_SIGMA = 4.0
"""Transitions whose means lie this many (pooled) standard deviations apart are "distinct":
two equal Gaussians this far apart are told apart 97.7 % of the time, above the 95 % aimed at."""
CRITERION = "fisher trace(Sw^-1 Sb) of the standardised pair, classes = next states"


@dataclass(frozen=True)
class ElementFit:
    """The fitted element with what the figures need: the trials' standardised features,
    their cluster and their ground-truth transition."""

    name: str
    observation: ElementObservation
    z: FloatArray
    cluster: tuple[str, ...]
    transition: tuple[tuple[str, str], ...]


def candidate_features(channels: tuple[str, ...]) -> tuple[Feature, ...]:
    return tuple(Feature(channel=c, stat=s) for c in channels for s in STATISTICS)  # type: ignore[arg-type]


def feature_matrix(trials: list[Trial], features: tuple[Feature, ...]) -> FloatArray:
    """Trials x features (SI); the std is the population one (ddof 0), as at run time."""
    out = np.empty((len(trials), len(features)))
    for i, t in enumerate(trials):
        for j, f in enumerate(features):
            x = t.series[f.channel]
            out[i, j] = np.mean(x) if f.stat == "mean" else np.std(x)
    return out


def standardise(x: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(z, center, scale): a constant column gets scale 1 (it then carries no information)."""
    center = x.mean(axis=0)
    scale = x.std(axis=0)
    scale = np.where(scale > 1e-12 * np.maximum(1.0, np.abs(center)), scale, 1.0)
    return (x - center) / scale, center, scale


def fisher_score(z: FloatArray, classes: list[str]) -> float:
    """trace(Sw^-1 Sb): between-class over within-class scatter (Sw floored like the
    clusters' covariances, so that perfectly tight classes still give a finite score)."""
    mu = z.mean(axis=0)
    d = z.shape[1]
    sw = np.zeros((d, d))
    sb = np.zeros((d, d))
    for c in sorted(set(classes)):
        zc = z[[k == c for k in classes]]
        m = zc.mean(axis=0)
        sw += (zc - m).T @ (zc - m)
        sb += len(zc) * np.outer(m - mu, m - mu)
    n = len(z)
    sw = sw / n + COVARIANCE_FLOOR * np.eye(d)
    return float(np.trace(np.linalg.solve(sw, sb / n)))


def select_features(x: FloatArray, features: tuple[Feature, ...],
                    classes: list[str]) -> tuple[tuple[int, int], dict[str, float]]:
    """The best pair of columns by :func:`fisher_score`, and every pair's score."""
    z, _, _ = standardise(x)
    scores: dict[str, float] = {}
    best: tuple[int, int] = (0, 1)
    best_score = -1.0
    for i, j in itertools.combinations(range(len(features)), 2):
        s = fisher_score(z[:, [i, j]], classes)
        scores[f"{features[i].name} + {features[j].name}"] = round(s, 6)
        if s > best_score + 1e-9:
            best, best_score = (i, j), s
    return best, scores


def distinguishable(z: FloatArray, transitions: list[tuple[str, str]]
                    ) -> set[frozenset[tuple[str, str]]]:
    """The pairs of transitions ending in different states whose mean features lie at least
    :data:`DISTINCT_SIGMA` apart in Mahalanobis distance (the pooled within-transition
    covariance): the pairs a clustering should keep apart. Transitions whose outcomes look
    alike (two different "stayed put" states, say) cannot be told apart by any clustering;
    the distinction rate does not ask it to."""
    keys = sorted(set(transitions))
    names = [f"{a}>{b}" for a, b in transitions]
    cov = pooled_covariance(z, names) + COVARIANCE_FLOOR * np.eye(z.shape[1])
    means = {t: z[[tt == t for tt in transitions]].mean(axis=0) for t in keys}
    out = set()
    for a, b in itertools.combinations(keys, 2):
        d = means[a] - means[b]
        if a[1] != b[1] and float(d @ np.linalg.solve(cov, d)) >= DISTINCT_SIGMA ** 2:
            out.add(frozenset((a, b)))
    return out


def distinction_rate(cluster: list[int], transitions: list[tuple[str, str]],
                     distinct: set[frozenset[tuple[str, str]]]) -> float:
    """The share of trials whose cluster names their outcome: a trial counts when its cluster
    is the majority cluster of its own transition and of no transition that is
    :func:`distinguishable` from it. Splitting a transition's trials over clusters, and
    merging transitions that can be told apart, both lower it (docs/observation.md)."""
    by_t: dict[tuple[str, str], Counter[int]] = {}
    for c, t in zip(cluster, transitions, strict=True):
        by_t.setdefault(t, Counter())[c] += 1
    major = {t: min(cnt, key=lambda c: (-cnt[c], c)) for t, cnt in by_t.items()}
    clash = {t for t in major for u in major
             if major[t] == major[u] and frozenset((t, u)) in distinct}
    good = sum(1 for c, t in zip(cluster, transitions, strict=True)
               if c == major[t] and t not in clash)
    return good / len(cluster)


def ward_clusters(z: FloatArray, k: int) -> list[int]:
    if k == 1 or len(z) < 2:
        return [0] * len(z)
    # scikit-learn costs ~2 s to import: only learning clusters, so every other command
    # (check's 1 s budget among them) starts without it.
    from sklearn.cluster import AgglomerativeClustering

    return [int(c) for c in AgglomerativeClustering(n_clusters=k, linkage="ward").fit_predict(z)]


def choose_clusters(z: FloatArray, transitions: list[tuple[str, str]]
                    ) -> tuple[list[int], dict[str, float]]:
    """Ward clusterings for k = 1..K; the smallest k of the highest distinction rate."""
    ends = len({t[1] for t in transitions})
    top = min(len(z), MAX_CLUSTERS, max(2, 2 * ends))
    distinct = distinguishable(z, transitions)
    rates: dict[str, float] = {}
    best: list[int] = [0] * len(z)
    best_rate = -1.0
    for k in range(1, top + 1):
        cl = ward_clusters(z, k)
        r = distinction_rate(cl, transitions, distinct)
        rates[str(k)] = round(r, 6)
        if r > best_rate + 1e-12:
            best, best_rate = cl, r
    return best, rates


def gaussian(z: FloatArray, pooled: FloatArray) -> tuple[FloatArray, FloatArray]:
    mean = z.mean(axis=0)
    cov = np.cov(z.T, ddof=1) if len(z) >= OWN_COVARIANCE_MIN else pooled
    return mean, cov + COVARIANCE_FLOOR * np.eye(z.shape[1])


def pooled_covariance(z: FloatArray, labels: list[str]) -> FloatArray:
    d = z.shape[1]
    s = np.zeros((d, d))
    dof = 0
    for lab in set(labels):
        zc = z[[k == lab for k in labels]]
        if len(zc) > 1:
            s += (zc - zc.mean(axis=0)).T @ (zc - zc.mean(axis=0))
            dof += len(zc) - 1
    return s / dof if dof > 0 else np.eye(d)


def fit_gaussians(z: FloatArray, labels: list[str], order: list[str]
                  ) -> list[tuple[str, FloatArray, FloatArray]]:
    """(label, mean, covariance) of every label in ``order`` that has a member."""
    pooled = pooled_covariance(z, labels)
    out = []
    for lab in order:
        zc = z[[k == lab for k in labels]]
        if len(zc):
            out.append((lab, *gaussian(zc, pooled)))
    return out


def nearest(gaussians: list[tuple[str, FloatArray, FloatArray]], z: FloatArray) -> str:
    d2 = [float((z - m) @ np.linalg.solve(c, z - m)) for _, m, c in gaussians]
    return gaussians[int(np.argmin(d2))][0]


def loocv(z: FloatArray, labels: list[str], order: list[str]) -> list[str]:
    """Each trial's label as predicted by the Gaussians fitted to all the other trials."""
    predicted = []
    for i in range(len(z)):
        rest = [k for k in range(len(z)) if k != i]
        g = fit_gaussians(z[rest], [labels[k] for k in rest], order)
        predicted.append(nearest(g, z[i]) if g else labels[i])
    return predicted


def fit_element(name: str, trials: list[Trial], channels: tuple[str, ...]) -> ElementFit:
    features = candidate_features(channels)
    x = feature_matrix(trials, features)
    transitions = [(t.initial_state, t.next_state) for t in trials]
    (i, j), scores = select_features(x, features, [t[1] for t in transitions])
    z, center, scale = standardise(x[:, [i, j]])
    raw, rates = choose_clusters(z, transitions)
    # Labels c1..ck in the order of the clusters' centres along the first feature: the
    # same data give the same names whatever order the clustering numbered them in.
    centres = {c: tuple(z[[k == c for k in raw]].mean(axis=0)) for c in set(raw)}
    rank = {c: n for n, c in enumerate(sorted(centres, key=lambda c: centres[c]), start=1)}
    labels = [f"c{rank[c]}" for c in raw]
    order = [f"c{n}" for n in range(1, len(rank) + 1)]
    predicted = loocv(z, labels, order)
    confusion = [[sum(1 for a, p in zip(labels, predicted, strict=True) if a == t and p == q)
                  for q in order] for t in order]
    clusters = []
    for lab, mean, cov in fit_gaussians(z, labels, order):
        ends = Counter(t[1] for t, lb in zip(transitions, labels, strict=True) if lb == lab)
        clusters.append(Cluster(label=lab, mean=(float(mean[0]), float(mean[1])),
                                cov=((float(cov[0, 0]), float(cov[0, 1])),
                                     (float(cov[1, 0]), float(cov[1, 1]))),
                                members=labels.count(lab),
                                majority_next_state=min(ends, key=lambda s: (-ends[s], s))))
    rows = []
    for t in sorted(set(transitions), key=lambda t: (state_key(t[0]), state_key(t[1]))):
        mine = [k for k, tt in enumerate(transitions) if tt == t]
        own = Counter(labels[k] for k in mine)
        rows.append(TransitionRow(
            initial_state=t[0], next_state=t[1], trials=len(mine),
            label_counts=dict(sorted(Counter(predicted[k] for k in mine).items())),
            majority_label=min(own, key=lambda c: (-own[c], c))))
    hits = sum(1 for a, p in zip(labels, predicted, strict=True) if a == p)
    observation = ElementObservation(
        features=(features[i], features[j]), feature_scores=scores, criterion=CRITERION,
        center=(float(center[0]), float(center[1])), scale=(float(scale[0]), float(scale[1])),
        clusters=tuple(clusters), distinction_rate=rates[str(len(order))],
        distinction_by_k=rates, transitions=tuple(rows), confusion_labels=tuple(order),
        confusion=tuple(tuple(r) for r in confusion), loocv_accuracy=hits / len(trials))
    return ElementFit(name, observation, z, tuple(labels), tuple(transitions))


def initial_concept(data: Dataset, given: dict[str, float] | None
                    ) -> tuple[dict[str, float], str]:
    """The belief the tree starts from, and where it came from: the one given, else the
    dataset header's measured concept, else S0 itself if trials started there (the tree
    then begins with the element that leaves S0), else none (``design`` then asks for one)."""
    if given is not None:
        return given, "given"
    if data.initial_concept:
        return data.initial_concept, "dataset header"
    if any(t.initial_state == "S0" for t in data.trials):
        return {"S0": 1.0}, "S0 (no initial_concept in the dataset header)"
    return {}, "none"


def fit_observation_model(data: Dataset, goal: str = "S18",
                          initial_belief: dict[str, float] | None = None
                          ) -> tuple[ObservationModel, list[ElementFit]]:
    """The model of every element with trials (an element needs at least 2)."""
    fits = []
    for name in data.elements:
        trials = [t for t in data.trials if t.element == name]
        if not trials:
            continue
        if len(trials) < 2:
            raise ModelError(data.path, f"element {name!r} has 1 trial; at least 2 are needed")
        fits.append(fit_element(name, trials, data.channels))
    if not fits:
        raise ModelError(data.path, "no element has trials")
    belief, source = initial_concept(data, initial_belief)
    model = ObservationModel(
        task=data.task, channels=data.channels, sample_period_s=data.sample_period_s,
        goal=goal, initial_belief=belief, elements={f.name: f.observation for f in fits},
        goal_check=fit_goal_check(list(data.trials), data.channels, goal),
        provenance={"dataset": data.path, "trials": len(data.trials),
                    "rows_left_out": data.left_out,
                    "covariance_floor": COVARIANCE_FLOOR, "initial_belief": source})
    # A concept on a state the trials never name (--initial-belief S44=1 for S4) would be
    # written, and refused by every reader of the model.
    problem = belief_problem(model, belief, "--initial-belief" if source == "given"
                             else "initial_concept")
    if problem is not None:
        raise ModelError(data.path, problem)
    return model, fits
