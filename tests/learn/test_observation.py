"""The observation learner on SYNTHETIC trials (tests/learn/synthetic_peg.py): it keeps the
features that tell the outcomes apart, finds the clusters the made-up world has, classifies
left-out trials right, and its pieces agree with scipy's own Ward linkage and Mahalanobis
distance."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.cluster.hierarchy import fcluster, linkage
from scipy.spatial.distance import mahalanobis

from dsl import observation_model as om
from learn.errors import ModelError
from learn.observation import (
    distinction_rate,
    fisher_score,
    fit_observation_model,
    ward_clusters,
)
from learn.peg_dataset import read_dataset
from tests.learn.synthetic_peg import CONCEPT, next_state, trial, write_dataset
from tests.paths import TASKS


def test_every_element_is_classified_right_when_left_out(fitted: om.ObservationModel) -> None:
    for name, e in fitted.elements.items():
        assert e.loocv_accuracy >= 0.95, name
        assert sum(map(sum, e.confusion)) == sum(r.trials for r in e.transitions)


def test_the_clusters_are_the_worlds_outcomes(fitted: om.ObservationModel) -> None:
    # Downward either inserts or stays put: two clusters, the insertions all in one.
    down = fitted.element("Downward")
    assert len(down.clusters) == 2 and down.distinction_rate == 1.0
    ins = {r.majority_label for r in down.transitions if r.next_state == "S18"}
    stay = {r.majority_label for r in down.transitions if r.next_state != "S18"}
    assert len(ins) == 1 and len(stay) == 1 and ins != stay
    # Downward's outcomes differ in mean Fz (-1 N against -10 N): that feature is kept.
    assert "mean(Fz)" in [f.name for f in down.features]
    # Right moves S1 off (a side force): its own cluster, apart from all the stayed-puts.
    right = fitted.element("Right")
    moved = [r for r in right.transitions if r.initial_state != r.next_state]
    assert [(r.initial_state, r.next_state) for r in moved] == [("S1", "S7")]
    assert all(r.majority_label != moved[0].majority_label
               for r in right.transitions if r is not moved[0])


def test_the_transition_model_is_the_worlds(fitted: om.ObservationModel) -> None:
    for name, e in fitted.elements.items():
        for s in ("S1", "S2", "S4", "S12", "S7", "S8"):
            assert om.next_state_probabilities(e, s) == {next_state(name, s): 1.0}
    assert fitted.initial_belief == CONCEPT


def test_classify_labels_a_fresh_outcome_like_its_transition(
        fitted: om.ObservationModel) -> None:
    for seed in range(20):
        t = trial("Downward", "S4", 10_000 + seed)
        series = {c: np.asarray(v) for c, v in t["series"].items()}
        row = next(r for r in fitted.element("Downward").transitions
                   if r.initial_state == "S4")
        assert om.classify(fitted, "Downward", series) == row.majority_label
        seen = om.observe(fitted, "Downward", series)
        assert seen.features["mean(Fz)"] == pytest.approx(np.mean(series["Fz"]))
        assert min(seen.distances, key=seen.distances.__getitem__) == seen.label


def test_the_model_survives_save_and_load(fitted: om.ObservationModel, tmp_path: Path) -> None:
    fitted.save(tmp_path / "m.json")
    assert om.load(tmp_path / "m.json") == fitted
    with pytest.raises(FileExistsError):
        fitted.save(tmp_path / "m.json")


def test_a_bad_model_file_is_named_with_the_key(fitted: om.ObservationModel,
                                                tmp_path: Path) -> None:
    data = json.loads(fitted.model_dump_json())
    data["elements"]["Downward"]["scale"] = [0.0, 1.0]
    (tmp_path / "bad.json").write_text(json.dumps(data))
    with pytest.raises(om.ObservationModelError, match=r"elements\.Downward"):
        om.load(tmp_path / "bad.json")
    data["version"] = 7
    (tmp_path / "v7.json").write_text(json.dumps(data))
    with pytest.raises(om.ObservationModelError, match="version 7"):
        om.load(tmp_path / "v7.json")


@pytest.mark.parametrize(("edit", "says"), [
    (lambda d: d["clusters"][0].update(cov=[[0.0, 0.0], [0.0, 0.0]]),
     r"clusters\.0\.cov: not positive definite"),
    (lambda d: d["clusters"][0].update(cov=[[1.0, 0.5], [0.2, 1.0]]),
     r"clusters\.0\.cov: not symmetric"),
    (lambda d: d["clusters"][0].update(mean=[float("nan"), 0.0]),
     r"clusters\.0\.mean\.0: NaN is not a finite number"),
    (lambda d: d["features"][0].update(channel="Nope"),
     r"features\.0\.channel: 'Nope' is not one of the model's channels"),
])
def test_a_model_that_cannot_classify_is_refused_when_read(
        fitted: om.ObservationModel, tmp_path: Path, edit: Any, says: str) -> None:
    """check passed such a model and the run then failed (a singular covariance, an
    unknown channel): refused at load, naming the key."""
    data = json.loads(fitted.model_dump_json())
    edit(data["elements"]["Downward"])
    (tmp_path / "bad.json").write_text(json.dumps(data))
    with pytest.raises(om.ObservationModelError, match=r"elements\.Downward\." + says):
        om.load(tmp_path / "bad.json")


def _row(d: dict[str, Any]) -> dict[str, Any]:
    """Downward's first transition (S1 -> S1, 8 trials, {"c1": 8})."""
    row: dict[str, Any] = d["elements"]["Downward"]["transitions"][0]
    assert row["trials"] == 8 and row["label_counts"] == {"c1": 8}
    return row


@pytest.mark.parametrize(("edit", "says"), [
    # JSON true == 1 in Python: each of these read as the number it is not
    (lambda d: d.update(version=True), "observation model version true is not supported "
     "(this snapfit reads version 1): remake it with `assembly-run learn observation`"),
    (lambda d: _row(d).update(trials=True),
     "elements.Downward.transitions.0.trials: true is not a whole number"),
    (lambda d: d["elements"]["Downward"].update(center=[True, 0.0]),
     "elements.Downward.center.0: true is not a number"),
    # counts are of trials: a negative one made P(label) negative, and the designer and
    # the runtime's belief went on with it
    (lambda d: _row(d)["label_counts"].update(c1=-8), "elements.Downward.transitions.0."
     "label_counts.c1: -8 is less than 0; it must be >= 0"),
    (lambda d: _row(d)["label_counts"].update(c1=12), "elements.Downward.transitions.0."
     "label_counts: count 12 labels for 8 trials (each trial's left-out label is counted "
     "once: they must sum to trials)"),
    # NaN and Infinity anywhere: pydantic takes them as floats
    (lambda d: d["initial_belief"].update(S1=float("nan")),
     "initial_belief.S1: NaN is not a finite number"),
    (lambda d: d["initial_belief"].update(S1=float("inf")),
     "initial_belief.S1: Infinity is not a finite number"),
    (lambda d: d.update(sample_period_s=float("inf")),  # was a crash of check (exit 3)
     "sample_period_s: Infinity is not a finite number"),
    (lambda d: d["elements"]["Left"]["scale"].__setitem__(1, float("-inf")),
     "elements.Left.scale.1: -Infinity is not a finite number"),
    (lambda d: d["initial_belief"].update(S1=-0.25),
     "initial_belief.S1: -0.25 is less than 0; it must be >= 0"),
    # the designer counted the mass of a state the model does not name as lost, silently
    (lambda d: d["initial_belief"].update(S44=0.25),
     "initial_belief.S44: unknown state 'S44' (did you mean 'S4'?); the states the model "
     "names (its trials' starts and ends, and the goal) are S1, S2, S4, S7, S8, S12, S18"),
    (lambda d: d.update(initial_belief={"S1": 0.0, "S2": 0}),
     "initial_belief: every probability is 0; give the states their probabilities (the "
     "designer normalises the sum), or {} for no initial concept"),
])
def test_a_defect_of_the_model_file_is_refused_by_its_key(
        fitted: om.ObservationModel, tmp_path: Path, edit: Any, says: str) -> None:
    """A learned model is user data: every defect is an ObservationModelError naming the
    file and the key path, read before anything runs (check passed each of these)."""
    data = json.loads(fitted.model_dump_json())
    edit(data)
    (tmp_path / "bad.json").write_text(json.dumps(data))
    with pytest.raises(om.ObservationModelError) as info:
        om.load(tmp_path / "bad.json")
    assert info.value.path == str(tmp_path / "bad.json")
    assert info.value.reason == says


def _down(d: dict[str, Any]) -> dict[str, Any]:
    """Downward: clusters c1 (16 members, S1 and S2 stayed) and c2 (32, into S18), each
    trial left out labelled right (confusion [[16, 0], [0, 32]], accuracy 1)."""
    el: dict[str, Any] = d["elements"]["Downward"]
    assert el["confusion"] == [[16, 0], [0, 32]] and el["loocv_accuracy"] == 1.0
    return el


def test_the_accuracy_a_refusal_asks_for_is_taken(tmp_path: Path) -> None:
    """The refusal printed the share to 6 digits (0.981073 for the shipped Left), which the
    1e-9 tolerance refused again: it prints the share in full, and that value is read."""
    data = json.loads((TASKS / "models" / "peg_observation.json").read_text())
    left = data["elements"]["Left"]
    left["loocv_accuracy"] = round(left["loocv_accuracy"], 6)
    (tmp_path / "m.json").write_text(json.dumps(data))
    with pytest.raises(om.ObservationModelError) as info:
        om.load(tmp_path / "m.json")
    assert info.value.reason.startswith("elements.Left.loocv_accuracy: ")
    left["loocv_accuracy"] = float(info.value.reason.split("must be ")[1].split(" ")[0])
    (tmp_path / "m.json").write_text(json.dumps(data))
    assert om.load(tmp_path / "m.json").elements["Left"]


@pytest.mark.parametrize(("edit", "says"), [
    (lambda el: el.update(confusion=[[16, 0], [1, 32]]),
     "elements.Downward.confusion: holds 49 trials, the transitions 48 (each trial is "
     "counted once in both): its entries must sum to 48"),
    (lambda el: el["clusters"][0].update(members=20),
     "elements.Downward.clusters.0.members: 20, but the trials of cluster c1 in the "
     "confusion (its row 0) are 16: must be 16"),
    (lambda el: el.update(confusion=[[15, 1], [0, 32]]),
     "elements.Downward.confusion: column 0 (the trials labelled c1) holds 15, the "
     "transitions' label_counts 16: must be 16"),
    # the router's error rate is 1 - loocv_accuracy
    (lambda el: el.update(loocv_accuracy=0.5),
     "elements.Downward.loocv_accuracy: 0.5, but the confusion's diagonal holds 48 of its "
     "48 trials: must be 1.0 (48/48)"),
    (lambda el: el["transitions"][2].update(majority_label="c3"),
     "elements.Downward.transitions.2.majority_label: unknown label 'c3'; the clusters' "
     "labels are c1, c2"),
    (lambda el: el["clusters"][1].update(majority_next_state="s18"),
     "elements.Downward.clusters.1.majority_next_state: unknown state 's18' (did you mean "
     "'S18'?); the next states of its transitions are S1, S2, S18"),
])
def test_a_tally_that_disagrees_with_what_it_repeats_is_refused(
        fitted: om.ObservationModel, tmp_path: Path, edit: Any, says: str) -> None:
    """Members, the confusion's totals, the accuracy and the majorities were read as
    written, and the report (and the router's error rate) said what the model does not
    hold: refused by the key path, with the value it must have."""
    data = json.loads(fitted.model_dump_json())
    edit(_down(data))
    (tmp_path / "bad.json").write_text(json.dumps(data))
    with pytest.raises(om.ObservationModelError) as info:
        om.load(tmp_path / "bad.json")
    assert info.value.reason == says
    assert om.load(TASKS / "models" / "peg_observation.json").elements  # the shipped model


@pytest.mark.parametrize(("edit", "says"), [
    (lambda d: d.update(sample_period_s=0), "sample_period_s: 0 is not more than 0; it must "
     "be > 0"),
    (lambda d: d["elements"]["Downward"].update(distinction_rate=1.5),
     "elements.Downward.distinction_rate: 1.5 is more than 1; it must be <= 1"),
    (lambda d: d["elements"]["Downward"]["clusters"][0].update(label=3),
     "elements.Downward.clusters.0.label: 3 is not a string"),
    (lambda d: d.update(channels="Fz"), 'channels: "Fz" is not a list'),
    (lambda d: _row(d).update(label_counts=[]),
     "elements.Downward.transitions.0.label_counts: a list is not an object"),
    (lambda d: d["provenance"].update(dataset=[1]),  # str | int | float: none of them
     "provenance.dataset: a list is not a string, a whole number or a number"),
    (lambda d: d["elements"]["Downward"]["features"][0].update(stat="median"),
     "elements.Downward.features.0.stat: \"median\" is not 'mean' or 'std'"),
    (lambda d: d["elements"]["Downward"].update(center=[1.0]),
     "elements.Downward.center: has 1 item; it must have 2 items"),
    (lambda d: d["elements"]["Downward"]["clusters"][0].update(cov=[[1, 0], [0, 1], [0, 0]]),
     "elements.Downward.clusters.0.cov: has 3 items; it must have 2 items"),
    (lambda d: d["elements"]["Downward"].update(clusters=[]),
     "elements.Downward.clusters: has 0 items; it must have at least 1 item"),
    (lambda d: d["elements"]["Downward"].pop("criterion"),
     "elements.Downward.criterion: missing (`assembly-run learn observation` writes it)"),
    (lambda d: d.update(goal_check=3), "goal_check: 3 is not an object"),
    # unknown keys: as the approach model refuses them (dsl.name_suggestions.unknown_key)
    (lambda d: d.update(initial_concept={}),
     "initial_concept: unknown key 'initial_concept' (did you mean 'initial_belief'?); the "
     "keys of an observation model are "
     "format, version, task, channels, sample_period_s, goal, initial_belief, elements, "
     "provenance, goal_check"),
    (lambda d: d["goal_check"]["terms"][0].update(magnitud=True),
     "goal_check.terms.0.magnitud: unknown key 'magnitud' (did you mean 'magnitude'?); the "
     "keys of goal_check.terms.0 are channel, magnitude, center, scale, weight, goal_low, "
     "goal_high, bounded"),
])
def test_a_defect_pydantic_finds_is_said_in_plain_words(
        fitted: om.ObservationModel, tmp_path: Path, edit: Any, says: str) -> None:
    """The reasons kept pydantic's wording ("Input should be a valid integer", "Field
    required", "Extra inputs are not permitted"): now what is wrong and what would be
    right, as the snap and approach model readers say it."""
    data = json.loads(fitted.model_dump_json())
    edit(data)
    (tmp_path / "bad.json").write_text(json.dumps(data))
    with pytest.raises(om.ObservationModelError) as info:
        om.load(tmp_path / "bad.json")
    assert info.value.reason == says


def test_an_initial_belief_that_does_not_sum_to_1_is_read_as_weights(
        fitted: om.ObservationModel, tmp_path: Path) -> None:
    """The designer normalises the initial concept (learn.tree_design.design), so weights
    that do not sum to 1 are read as they are, and an empty one is no concept."""
    data = json.loads(fitted.model_dump_json())
    for belief in ({"S1": 2.0, "S4": 2.0, "S18": 1.0}, {}):
        data["initial_belief"] = belief
        path = tmp_path / f"m{len(belief)}.json"
        path.write_text(json.dumps(data))
        assert om.load(path).initial_belief == belief


def test_an_initial_belief_on_a_dead_end_the_model_names_is_read(
        fitted: om.ObservationModel, tmp_path: Path) -> None:
    """A state trials ended in but none started from (``aborted``, a state without a
    recipe) is a dead end the designer counts as lost and reports: the concept measured by
    the preparation may hold one, so it is not refused."""
    data = json.loads(fitted.model_dump_json())
    # S4 -> S18 made S4 -> aborted: the other trials of its cluster still end in S18, the
    # cluster's majority (S1 -> aborted left cluster c1 no trial ending in its S1)
    _down(data)["transitions"][2]["next_state"] = "aborted"
    data["initial_belief"] = {"S1": 0.9, "aborted": 0.1}
    (tmp_path / "m.json").write_text(json.dumps(data))
    model = om.load(tmp_path / "m.json")
    assert "aborted" in model.states and "aborted" not in model.elements["Downward"].initial_states


def test_ward_agrees_with_scipy() -> None:
    rng = np.random.default_rng(3)
    z = np.concatenate([rng.normal(m, 0.3, (15, 2)) for m in ((0, 0), (4, 0), (0, 5))])
    ours = ward_clusters(z, 3)
    theirs = fcluster(linkage(z, method="ward"), t=3, criterion="maxclust")
    # The same partition, whatever the numbering: the pairs together are the same pairs.
    same_ours = np.equal.outer(ours, ours)
    same_theirs = np.equal.outer(theirs, theirs)
    assert (same_ours == same_theirs).all()


def test_mahalanobis_agrees_with_scipy(fitted: om.ObservationModel) -> None:
    e = fitted.element("Right")
    z = np.array([0.3, -1.2])
    ours = om.mahalanobis_distances(e, z)
    for d, c in zip(ours, e.clusters, strict=True):
        vi = np.linalg.inv(np.asarray(c.cov))
        assert d == pytest.approx(mahalanobis(z, np.asarray(c.mean), vi), rel=1e-9)


def test_the_distinction_rate_punishes_splitting_and_merging() -> None:
    t = [("S1", "S1")] * 4 + [("S4", "S18")] * 4
    apart = {frozenset(((("S1", "S1")), ("S4", "S18")))}
    assert distinction_rate([0, 0, 0, 0, 1, 1, 1, 1], t, apart) == 1.0
    assert distinction_rate([0] * 8, t, apart) == 0.0           # merged
    assert distinction_rate([0, 0, 2, 2, 1, 1, 1, 3], t, apart) == pytest.approx(5 / 8)
    # Transitions that look alike may share a cluster: nothing lost.
    assert distinction_rate([0] * 8, t, set()) == 1.0


def test_the_fisher_score_prefers_the_separating_feature() -> None:
    rng = np.random.default_rng(0)
    classes = ["a"] * 20 + ["b"] * 20
    good = np.r_[rng.normal(0, 1, 20), rng.normal(5, 1, 20)]
    noise = rng.normal(0, 1, 40)
    assert fisher_score(np.c_[good, noise], classes) > 5 * fisher_score(
        np.c_[noise, rng.normal(0, 1, 40)], classes)


def test_an_element_with_one_trial_is_refused(tmp_path: Path) -> None:
    path = write_dataset(tmp_path / "d.jsonl", per_pair=1)
    lines = path.read_text().splitlines()
    first_left = next(ln for ln in lines[1:] if '"Left"' in ln)
    keep = [lines[0], first_left] + [ln for ln in lines[1:] if '"Left"' not in ln]
    path.write_text("\n".join(keep) + "\n")
    data = read_dataset(path)
    assert sum(1 for t in data.trials if t.element == "Left") == 1
    with pytest.raises(ModelError, match="'Left' has 1 trial"):
        fit_observation_model(data)


def test_the_initial_concept_comes_from_the_header_else_from_s0(tmp_path: Path) -> None:
    path = write_dataset(tmp_path / "none.jsonl", per_pair=2, concept=None)
    model, _ = fit_observation_model(read_dataset(path))
    assert model.initial_belief == {} and model.provenance["initial_belief"] == "none"
    lines = path.read_text().splitlines()
    row = json.loads(lines[1])
    row["initial_state"] = "S0"
    (tmp_path / "s0.jsonl").write_text("\n".join([lines[0], json.dumps(row), *lines[2:]]))
    model, _ = fit_observation_model(read_dataset(tmp_path / "s0.jsonl"))
    assert model.initial_belief == {"S0": 1.0}
    model, _ = fit_observation_model(read_dataset(path), initial_belief={"S4": 1.0})
    assert model.initial_belief == {"S4": 1.0} and model.provenance["initial_belief"] == "given"
    # a concept on a state the trials never name was written, and refused by every reader
    with pytest.raises(ModelError, match=r"--initial-belief\.S44: unknown state 'S44' "
                       r"\(did you mean 'S4'\?\)"):
        fit_observation_model(read_dataset(path), initial_belief={"S44": 1.0})


def test_the_preparations_own_rows_and_concept_are_read(tmp_path: Path) -> None:
    # The shapes `assembly-run prepare` writes: the concept as its record of the Downward
    # trials from S0, rows whose element never ran or whose start is unknown (left out),
    # a safety stop (a dead end, whatever contact the truth saw).
    path = write_dataset(tmp_path / "d.jsonl", per_pair=2)
    lines = path.read_text().splitlines()
    head = json.loads(lines[0])
    head["initial_concept"] = {"from": "S0", "element": "Downward", "trials": 4,
                               "next_states": {"S5": 3, "S9": 1}}
    rows = [json.loads(ln) for ln in lines[1:]]
    rows[0]["end_reason"] = "not_run"
    rows[0]["series"] = {"Fy": [], "Fz": [], "Mtheta": []}
    rows[1]["initial_state"] = None
    rows[2]["end_reason"] = "abort:force"
    path.write_text("\n".join(json.dumps(r) for r in [head, *rows]) + "\n")
    data = read_dataset(path)
    assert data.initial_concept == {"S5": 0.75, "S9": 0.25}
    assert data.left_out == 2 and len(data.trials) == len(rows) - 2
    assert data.trials[0].next_state == "aborted"


def test_label_given_state_sums_the_transitions(fitted: om.ObservationModel) -> None:
    down = fitted.element("Downward")
    table = om.label_given_state(down)
    ins = next(r.majority_label for r in down.transitions if r.next_state == "S18")
    assert table["S4"][ins] == pytest.approx(1.0)
    assert all(sum(row.values()) == pytest.approx(1.0) for row in table.values())
    smooth = om.label_given_state(down, smoothing=1.0)
    assert min(min(row.values()) for row in smooth.values()) > 0.0
