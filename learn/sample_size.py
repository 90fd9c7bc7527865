"""When a learned model rests on too few examples to trust, and what to say about it.

Both learners fit statistics of a sweep's runs: the snap detector a mean and covariance of
the windows around the true snaps (18 numbers per window by default), the approach model
a mean and spread of each search's contact points. With a handful of runs either is a
guess: a 3-run spread makes a fast phase that the next box position may not fit. The
models are still written (a small sweep is how one tries the workflow); the command says
that the sample is small. docs/learning.md and docs/approach.md train on 20 runs.
"""

from __future__ import annotations

FEW_SAMPLES = 10
"""Below this many examples, a learner's command notes that its model is a guess."""


def few_note(n: int, what: str, learned: str) -> str | None:
    """A ``note:`` line when ``n`` examples (``what``: "snaps", "contacts of y_search") are
    below :data:`FEW_SAMPLES`, else None. ``learned``: what they were used for."""
    if n >= FEW_SAMPLES:
        return None
    return (f"note: {learned} from {n} {what}: too few to trust (the shipped models are "
            f"trained on 20 runs); sweep more seeds before relying on it")


__all__ = ["FEW_SAMPLES", "few_note"]
