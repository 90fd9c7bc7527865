"""learn.sample_size: the note a learner prints for a model fitted from few examples, and
the shipped models' sample sizes it cites, which are the shipped files' own."""

from __future__ import annotations

import json

from learn.sample_size import (
    FEW_SAMPLES,
    SHIPPED_APPROACH_MODEL_RUNS,
    SHIPPED_SNAP_MODEL_SNAPS,
    few_note,
)
from tests.paths import ROOT

MODELS = ROOT / "tasks" / "models"


def test_below_the_bound_there_is_a_note_and_from_it_none() -> None:
    assert few_note(FEW_SAMPLES, "snaps", "mu is fitted", 40) is None
    note = few_note(FEW_SAMPLES - 1, "contacts", "y_search's profile is fitted", 20)
    assert note == (f"note: y_search's profile is fitted from {FEW_SAMPLES - 1} contacts: too "
                    "few to trust (the shipped model is fitted on 20 contacts); sweep more "
                    "seeds before relying on it")


def test_the_cited_snap_count_is_the_shipped_snap_model_s() -> None:
    """The note said "the shipped models are trained on 20 runs" while snap.json was fitted
    on the 40 snaps of seeds 1000-1039 (docs/learning.md, and explain, say so)."""
    provenance = json.loads((MODELS / "snap.json").read_text(encoding="utf-8"))["provenance"]
    assert provenance["snaps"] == SHIPPED_SNAP_MODEL_SNAPS == len(provenance["seeds"])
    learning = (ROOT / "docs" / "learning.md").read_text(encoding="utf-8")
    assert f"# the training sweep ({SHIPPED_SNAP_MODEL_SNAPS} runs)" in learning


def test_the_cited_contact_count_is_each_shipped_approach_profile_s() -> None:
    model = json.loads((MODELS / "approach.json").read_text(encoding="utf-8"))
    assert len(model["seeds"]) == SHIPPED_APPROACH_MODEL_RUNS
    assert {p["runs"] for p in model["profiles"].values()} == {SHIPPED_APPROACH_MODEL_RUNS}
