"""The tree designer on the SYNTHETIC world of tests/learn/synthetic_peg.py, where the best
tree is known by hand: Downward; if it stayed put, Left tells S1 from S2 (S2 slides onto the
right rim), Right then moves S1 onto the left rim, and Downward inserts."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from dsl import observation_model as om
from learn.observation import fit_observation_model
from learn.peg_dataset import read_dataset
from learn.tree_design import (
    Node,
    Weights,
    design,
    entropy_bits,
    replan,
    steps_to_goal,
    tree_document,
    tree_text,
)
from tests.learn.synthetic_peg import write_dataset


@pytest.fixture
def model(fitted: om.ObservationModel) -> om.ObservationModel:
    """The shared synthetic model (tests/learn/conftest.py), by this module's name."""
    return fitted


def leaves(node: Node, reach: float = 1.0) -> list[tuple[float, Node]]:
    if node.element is None:
        return [(reach, node)]
    return [leaf for p, child in node.branches.values() for leaf in leaves(child, reach * p)]


def test_the_tree_is_the_one_found_by_hand(model: om.ObservationModel) -> None:
    root, report = design(model, model.initial_belief)
    doc = root.to_json()
    assert doc["element"] == "Downward"
    down = model.element("Downward")
    ins = next(r.majority_label for r in down.transitions if r.next_state == "S18")
    stay = next(r.majority_label for r in down.transitions if r.next_state == "S1")
    assert doc["branches"][ins] == {"result": "success"}
    assert doc["branches"][stay]["element"] in ("Left", "Right")
    # Half the concept inserts at once (1 element), S2 needs 3, S1 needs 4.
    assert report.depth == 4
    assert report.expected_elements == pytest.approx(0.5 * 1 + 0.25 * 3 + 0.25 * 4)
    assert report.success_probability == pytest.approx(1.0)


def test_every_success_leaf_believes_in_the_goal_alone(model: om.ObservationModel) -> None:
    root, _ = design(model, model.initial_belief)
    for _reach, leaf in leaves(root):
        assert leaf.result == "success"
        assert leaf.belief == {"S18": 1.0}
    assert sum(r for r, _ in leaves(root)) == pytest.approx(1.0)


def test_the_depth_bound_ends_branches_and_is_reported(model: om.ObservationModel) -> None:
    root, report = design(model, model.initial_belief, depth_bound=2)
    assert report.depth == 2
    # S1 and S2 are not in by element 2: their quarter each ends at the bound.
    assert report.depth_bound_probability == pytest.approx(0.5)
    assert report.success_probability == pytest.approx(0.5)
    assert {leaf.result for _, leaf in leaves(root)} == {"success", "failure"}


def test_replanning_starts_from_the_belief_it_is_given(model: om.ObservationModel) -> None:
    assert replan(model, {"S7": 1.0}, 3)["element"] == "Downward"
    tree = replan(model, {"S1": 1.0}, 5)
    assert tree["element"] == "Right"
    assert all(b["element"] == "Downward" for b in tree["branches"].values())
    assert replan(model, {"S18": 1.0}, 5) == {"result": "success"}


def test_an_avoided_element_is_not_the_roots_but_may_come_later(
        model: om.ObservationModel) -> None:
    """``avoid`` (the runtime's cycle rule) rules an element out as the first choice
    only: from S1 or S2 the tree starts with Left (then Right where the peg was on the
    other side), avoiding Left it starts with Right and still uses Left after it; from S7
    only Downward moves the peg, so avoiding it leaves a failure leaf (the runtime then
    keeps its planned branch)."""
    belief = {"S1": 0.5, "S2": 0.5}
    assert replan(model, belief, 5)["element"] == "Left"
    tree = replan(model, belief, 5, avoid=frozenset({"Left"}))
    assert tree["element"] == "Right"
    assert any(b.get("element") == "Left" for b in tree["branches"].values())
    assert replan(model, {"S7": 1.0}, 5, avoid=frozenset({"Downward"})) == {
        "result": "failure"}


def test_a_belief_no_element_was_tried_from_is_a_failure(model: om.ObservationModel) -> None:
    root, report = design(model, {"S9": 1.0})
    assert root.result == "failure" and report.dead_probability == pytest.approx(1.0)
    # Part of the mass on such a state: lost, and the tree plans for the rest.
    root, report = design(model, {"S9": 0.2, "S7": 0.8})
    assert report.dead_probability == pytest.approx(0.2)
    assert root.element == "Downward" and report.success_probability == pytest.approx(0.8)


def test_a_trace_on_a_state_one_element_was_not_tried_from_does_not_rule_it_out(
        model: om.ObservationModel) -> None:
    """Downward with its trials from S1 taken away: from 99 % S7 (Downward inserts) and 1 %
    S1, Downward is still chosen, that 1 % counted lost (dead) for it, instead of Downward
    being ruled out for a trace of mass (the tree runs' rare states made a third of a
    designed tree end stuck that way)."""
    down = model.elements["Downward"]
    cut = down.model_copy(update={"transitions": tuple(
        r for r in down.transitions if r.initial_state != "S1")})
    cut_model = model.model_copy(update={"elements": {**model.elements, "Downward": cut}})
    root, report = design(cut_model, {"S7": 0.99, "S1": 0.01}, 3)
    assert root.element == "Downward"
    assert report.dead_probability == pytest.approx(0.01)
    assert report.success_probability == pytest.approx(0.99)


def test_steps_to_goal_are_the_worlds(model: om.ObservationModel) -> None:
    h = steps_to_goal(model)
    assert h["S18"] == 0 and h["S4"] == h["S7"] == 1 and h["S1"] == h["S2"] == 2


def test_misclassifications_branch_the_tree(tmp_path: Path) -> None:
    # Noise near the level gaps: some labels are wrong when left out, yet at every decision
    # node the branch probabilities still sum to 1 and the goal is still reached.
    path = write_dataset(tmp_path / "noisy.jsonl", per_pair=6, seed=3, noise=3.0)
    noisy = fit_observation_model(read_dataset(path))[0]
    assert min(e.loocv_accuracy for e in noisy.elements.values()) < 1.0
    root, report = design(noisy, noisy.initial_belief, depth_bound=6)

    def check(node: Node) -> None:
        if node.element is not None:
            assert sum(p for p, _ in node.branches.values()) == pytest.approx(1.0, abs=1e-3)
            for _, child in node.branches.values():
                check(child)

    check(root)
    assert report.success_probability + report.depth_bound_probability \
        + report.stuck_probability + report.pruned_probability \
        + report.dead_probability == pytest.approx(1.0)


def test_the_document_is_the_node_plus_its_belief(model: om.ObservationModel) -> None:
    root, report = design(model, model.initial_belief)
    doc = tree_document(root, report, Weights(), 8, "m.json")
    assert doc["initial_belief"] == model.initial_belief
    assert doc["element"] == "Downward" and set(doc["branches"]) == set(
        root.to_json()["branches"])
    assert doc["design"]["depth"] == 4
    text = tree_text(root)
    assert text.splitlines()[1] == "Downward" and text.count("success") == 3


def test_entropy_is_in_bits() -> None:
    assert entropy_bits({"a": 0.5, "b": 0.5}) == pytest.approx(1.0)
    assert entropy_bits({"S18": 1.0}) == 0.0


def test_blind_elements_give_a_fixed_sequence_that_still_inserts(tmp_path: Path) -> None:
    # Noise drowns every level: one cluster per element, no information. The design is then
    # a chain that covers every state of the concept: Downward, Right (S1 -> S7), Left
    # (S2 -> S8), Downward, each taken in doubt; the goal, once reached, stays.
    path = write_dataset(tmp_path / "blind.jsonl", per_pair=6, seed=3, noise=5.0)
    blind = fit_observation_model(read_dataset(path))[0]
    assert all(len(e.clusters) == 1 for e in blind.elements.values())
    root, report = design(blind, blind.initial_belief)
    chain = []
    node = root
    while node.element is not None:
        assert len(node.branches) == 1
        chain.append(node.element)
        node = next(iter(node.branches.values()))[1]
    assert node.result == "success" and report.success_probability == pytest.approx(1.0)
    assert chain[0] == "Downward" and chain[-1] == "Downward"
    assert {"Left", "Right"} <= set(chain)


def test_the_goal_stays_put_and_tells_nothing(model: om.ObservationModel) -> None:
    left = model.element("Left")
    out = om.predict(left, {"S18": 0.5, "S2": 0.5}, absorbing="S18")
    assert sum(p for p, _ in out.values()) == pytest.approx(1.0)
    for _, post in out.values():
        assert "S18" in post
    with pytest.raises(om.ObservationModelError, match="no trials from"):
        om.predict(left, {"S18": 1.0})


def test_a_blind_coin_flip_ends_at_the_bound_and_says_how_likely_the_goal_is(
        tmp_path: Path) -> None:
    # One element, every outcome the same constant series, half of the trials inserting:
    # no belief is ever the goal alone, so the chain runs to the bound, where the goal holds
    # 1 - 2^-depth of the mass.
    head = {"format": "snapfit.peg_dataset", "version": 1, "task": "x", "elements": ["A"],
            "channels": ["Fy", "Fz", "Mtheta"], "sample_period_s": 0.002,
            "initial_concept": {"S1": 1}}
    rows = [json.dumps(head)] + [json.dumps(
        {"element": "A", "seed": i, "initial_state": "S1",
         "next_state": "S18" if i % 2 else "S1",
         "series": {"Fy": [1.0] * 5, "Fz": [2.0] * 5, "Mtheta": [0.0] * 5}}) for i in range(6)]
    (tmp_path / "coin.jsonl").write_text("\n".join(rows))
    coin = fit_observation_model(read_dataset(tmp_path / "coin.jsonl"))[0]
    assert len(coin.element("A").clusters) == 1
    _, report = design(coin, coin.initial_belief, depth_bound=5)
    assert report.depth == 5 and report.depth_bound_probability == pytest.approx(1.0)
    assert report.success_probability == 0.0
    assert report.goal_probability == pytest.approx(1 - 2 ** -5)


def test_a_belief_the_trials_never_led_to_the_goal_from_ends_at_once(
        model: om.ObservationModel) -> None:
    # Left and Right from S12 stay put and Downward would insert: take Downward's trials
    # away and nothing leads S12 on; the designer says so instead of wandering to the bound.
    elements = {n: e for n, e in model.elements.items() if n != "Downward"}
    no_down = model.model_copy(update={"elements": elements})
    root, report = design(no_down, {"S12": 1.0})
    assert root.result == "failure" and report.stuck_probability == pytest.approx(1.0)
    assert report.depth == 0
