"""learn.sample_size: the note a learner prints for a model fitted from few examples."""

from __future__ import annotations

from learn.sample_size import FEW_SAMPLES, few_note


def test_below_the_bound_there_is_a_note_and_from_it_none() -> None:
    assert few_note(FEW_SAMPLES, "snaps", "mu is fitted") is None
    note = few_note(FEW_SAMPLES - 1, "contacts", "y_search's profile is fitted")
    assert note is not None and note.startswith(
        f"note: y_search's profile is fitted from {FEW_SAMPLES - 1} contacts: too few")
