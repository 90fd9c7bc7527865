"""When a learned model rests on too few examples to trust, and what to say about it.

Both learners fit statistics of a sweep's runs: the snap detector a mean and covariance of
the windows around the true snaps (18 numbers per window by default), the approach model
a mean and spread of each search's contact points. With a handful of runs either is a
guess: a 3-run spread makes a fast phase that the next box position may not fit. The
models are still written (a small sweep is how one tries the workflow); the command says
that the sample is small, beside what the shipped model of its kind was fitted on.
"""

from __future__ import annotations

FEW_SAMPLES = 10
"""Below this many examples, a learner's command notes that its model is a guess."""

SHIPPED_SNAP_MODEL_SNAPS = 40
"""The true snaps ``tasks/models/snap.json`` is fitted on: the 40 runs of seeds 1000-1039
(docs/learning.md, "Commands"; the file's ``provenance.snaps``)."""

SHIPPED_APPROACH_MODEL_RUNS = 20
"""The contacts each search of ``tasks/models/approach.json`` is fitted on: the 20 runs of
seeds 0-19 (docs/approach.md, "Remaking the fast task"; each profile's ``runs``)."""


def few_note(n: int, what: str, learned: str, shipped: int) -> str | None:
    """A ``note:`` line when ``n`` examples (``what``: "snaps", "contacts") are below
    :data:`FEW_SAMPLES`, else None. ``learned``: what they were used for; ``shipped``: how
    many of them the shipped model of that kind is fitted on (the constants above)."""
    if n >= FEW_SAMPLES:
        return None
    return (f"note: {learned} from {n} {what}: too few to trust (the shipped model is "
            f"fitted on {shipped} {what}); sweep more seeds before relying on it")


__all__ = ["FEW_SAMPLES", "SHIPPED_APPROACH_MODEL_RUNS", "SHIPPED_SNAP_MODEL_SNAPS",
           "few_note"]
