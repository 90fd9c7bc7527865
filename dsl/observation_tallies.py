"""An observation model element's tallies, checked against its transitions and clusters.

Some figures of an element are said twice in a model file: each cluster's ``members`` and
the rows of the leave-one-out ``confusion`` matrix both count the trials of a cluster, its
columns and the transitions' ``label_counts`` both count the trials given a label, and the
whole matrix and the transitions' ``trials`` both count the element's trials;
``loocv_accuracy`` is the matrix's diagonal over that total (the runtime's router takes its
error rate from it). A transition's ``majority_label`` is one of the clusters' labels, a
cluster's ``majority_next_state`` one of the transitions' next states. ``learn
observation`` writes them so; a file where they disagree was edited or damaged, and its
report (and the router's error rate) would say what the model does not hold. Every
refusal names the key path and the value it must have.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from dsl.contact_states import state_key
from dsl.name_suggestions import unknown

if TYPE_CHECKING:  # the model imports this module: only its type here
    from dsl.observation_model import ElementObservation

ACCURACY_TOLERANCE = 1e-9
"""How far ``loocv_accuracy`` may be from the diagonal's share [relative]: the float of a
JSON round trip, not a share rounded by hand (the refusal prints the share in full, so the
value it asks for is one that passes)."""


def tally_problem(name: str, el: ElementObservation) -> str | None:
    """The first tally of element ``name`` that disagrees with the figure it repeats
    (``key.path: ...; must be X``), or None. The validator of :class:`ElementObservation`
    has made the matrix square over the clusters' labels, and the reader each transition's
    label counts sum to its trials."""
    where = f"elements.{name}"
    labels = [c.label for c in el.clusters]
    trials = sum(r.trials for r in el.transitions)
    total = sum(sum(row) for row in el.confusion)
    if total != trials:
        return (f"{where}.confusion: holds {total} trials, the transitions {trials} (each "
                f"trial is counted once in both): its entries must sum to {trials}")
    for i, c in enumerate(el.clusters):
        row = sum(el.confusion[i])
        if c.members != row:
            return (f"{where}.clusters.{i}.members: {c.members}, but the trials of cluster "
                    f"{c.label} in the confusion (its row {i}) are {row}: must be {row}")
    for j, label in enumerate(labels):
        column = sum(row[j] for row in el.confusion)
        given = sum(r.label_counts.get(label, 0) for r in el.transitions)
        if column != given:
            return (f"{where}.confusion: column {j} (the trials labelled {label}) holds "
                    f"{column}, the transitions' label_counts {given}: must be {given}")
    hits = sum(el.confusion[i][i] for i in range(len(labels)))
    if not math.isclose(el.loocv_accuracy, hits / total, rel_tol=ACCURACY_TOLERANCE):
        return (f"{where}.loocv_accuracy: {el.loocv_accuracy!r}, but the confusion's "
                f"diagonal holds {hits} of its {total} trials: must be {hits / total!r} "
                f"({hits}/{total})")
    for j, r in enumerate(el.transitions):
        if r.majority_label not in labels:
            return (f"{where}.transitions.{j}.majority_label: "
                    + unknown("label", r.majority_label, labels, "the clusters' labels"))
    ends = sorted({r.next_state for r in el.transitions}, key=state_key)
    for i, c in enumerate(el.clusters):
        if c.majority_next_state not in ends:
            return (f"{where}.clusters.{i}.majority_next_state: "
                    + unknown("state", c.majority_next_state, ends,
                              "the next states of its transitions"))
    return None


__all__ = ["ACCURACY_TOLERANCE", "tally_problem"]
