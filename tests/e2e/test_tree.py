"""Task sequence trees run by the state machine's executor (runtime.tree) against the peg
scene's real contacts: a hand-made tiny observation model classifies each element's
sensed outcome, the branch of its label is taken, and the summary records each element,
its features, the label and the belief."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pytest

import dsl
from dsl.goal_check import GoalCheck, Term
from dsl.trees import TreeNode
from runtime.run_options import RunOptions
from runtime.run_result import Status
from runtime.tree import TreeRouter
from runtime.tree_sensing import features
from snapfit.runner import compile_for_scene, run_episode

TREE = Path(__file__).parent / "data" / "peg_tree.task"

# A tiny observation model, made by hand from three runs: the centroid of (Fz mean, Fz std)
# [N] over a Downward that ends free (its step) and one that is blocked (10 N reached).
MODEL = {"Downward": {"free": (0.0, 0.02), "blocked": (0.15, 1.0)}}


def nearest(element: str, series: Mapping[str, np.ndarray]) -> str:
    f = features(series)
    x = (f["mean(Fz)"], f["std(Fz)"])
    return min(MODEL[element], key=lambda lab: math.dist(x, MODEL[element][lab]))


@pytest.fixture(scope="module")
def compiled():  # type: ignore[no-untyped-def]
    return compile_for_scene(dsl.load(TREE))


@pytest.mark.parametrize(("seed", "labels", "inserted"), [
    (5, ["free", "free", "blocked"], True),  # the part 0.03 mm off: in the capture range
    (1, ["blocked"], False),  # 1.4 mm off: Downward lands beside the opening
])
def test_the_tree_takes_the_branch_of_each_label(compiled, seed: int, labels: list[str],  # type: ignore[no-untyped-def]
                                                 inserted: bool) -> None:
    """Seed 5 runs Downward three times (free, free, then blocked on the floor: the
    success leaf) and the truth says inserted; seed 1 is blocked at once (the failure
    leaf), not inserted: the verdict agrees with the truth both times. Each element's
    record has its features (mean and std of Fy, Fz, Mtheta and the pose y, z, theta), label,
    end and belief."""
    router = TreeRouter(compiled.task, nearest)
    report = run_episode(compiled, seed, RunOptions(router=router))
    r = report.result
    assert r.success == inserted == report.sim_truth["inserted"], r.reason
    tree = r.summary()["tree"]
    assert [e["label"] for e in tree["elements"]] == labels
    assert tree["n_elements"] == len(labels)
    for e in tree["elements"]:
        assert e["element"] == "Downward" and e["planned"]
        assert set(e["features"]) == {f"{k}({c})" for k in ("mean", "std")  # the model's
                                      for c in ("Fy", "Fz", "Mtheta", "y", "z", "theta")}
        assert e["element_end"] == ("threshold" if e["label"] == "blocked" else "step")
        assert e["belief"] == {"S9": 0.25, "S5": 0.375, "S6": 0.375}  # no model given
    visits = [v for v in r.states if v.name == "tree:Downward"]
    assert len(visits) == len(labels) and all(v.element == "Downward" for v in visits)


def test_a_label_not_planned_for_fails_or_goes_to_the_replanner(compiled) -> None:  # type: ignore[no-untyped-def]
    """A label without a branch ends the run in failure, saying so; with a re-plan hook,
    the run goes on with the subtree the hook returns (given the belief and the records)."""
    def odd(element: str, series: Mapping[str, np.ndarray]) -> str:
        return "sideways"

    report = run_episode(compiled, 5, RunOptions(router=TreeRouter(compiled.task, odd)))
    assert report.result.status is Status.FAILED
    assert "no branch for label 'sideways' after Downward" in report.result.reason
    assert report.result.summary()["tree"]["failure"] == report.result.reason

    asked = []

    def replan(belief: Mapping[str, float], records: list[dict[str, object]],
               avoid: frozenset[str]) -> TreeNode:
        asked.append((dict(belief), len(records)))
        return TreeNode(result="success") if len(records) > 1 else TreeNode(
            element="Downward", branches={"free": TreeNode(result="failure")})

    router = TreeRouter(compiled.task, odd, replan=replan)
    report = run_episode(compiled, 5, RunOptions(router=router))
    assert report.result.success
    assert [n for _, n in asked] == [1, 2]
    assert [e.get("replanned") for e in report.result.summary()["tree"]["elements"]] == [
        True, True]


def test_a_failure_leaf_asks_the_replanner(compiled) -> None:  # type: ignore[no-untyped-def]
    """Seed 1 is blocked at once: its branch is a failure leaf (a depth bound, to the
    designer). With a re-plan hook the run asks it from the belief there, marks the record
    'failure_leaf' and goes on with the subtree; without one it fails as before."""
    asked = []

    def replan(belief: Mapping[str, float], records: list[dict[str, object]],
               avoid: frozenset[str]) -> TreeNode:
        asked.append(len(records))
        return TreeNode(result="success")

    report = run_episode(compiled, 1, RunOptions(router=TreeRouter(compiled.task, nearest,
                                                                   replan=replan)))
    record = report.result.summary()["tree"]["elements"][0]
    assert asked == [1] and report.result.success
    assert (record["label"], record["replan_reason"]) == ("blocked", "failure_leaf")
    report = run_episode(compiled, 1, RunOptions(router=TreeRouter(compiled.task, nearest)))
    assert not report.result.success


def test_misclassify_swaps_labels_seeded_and_says_so(compiled) -> None:  # type: ignore[no-untyped-def]
    """--misclassify 1 swaps every label for another of its node's branches: seed 5's
    first Downward ends free but is taken for 'blocked' (the failure leaf), and the record
    keeps what the classifier said; the same seed swaps the same way twice."""
    outs = []
    for _ in range(2):
        router = TreeRouter(compiled.task, nearest, misclassify=1.0, seed=5)
        report = run_episode(compiled, 5, RunOptions(router=router))
        outs.append(report.result.summary()["tree"])
    assert outs[0] == outs[1]
    first = outs[0]["elements"][0]
    assert (first["label"], first["swapped_from"]) == ("blocked", "free")
    assert not report.result.success


def test_running_a_tree_without_an_observation_model_is_bad_input(
        capsys: pytest.CaptureFixture[str]) -> None:
    """run and check refuse a tree that names no observation model: exit 2, with where."""
    from snapfit.cli import main

    for cmd in ("run", "check"):
        assert main([cmd, str(TREE), "--out", "/tmp"] if cmd == "run" else [cmd, str(TREE)]) == 2
        assert "the tree names no observation model" in capsys.readouterr().err


def _with_goal_check(tmp_path: Path, below_m: float):  # type: ignore[no-untyped-def]
    """The synthetic observation model with a sensed goal test "in when the last z is
    below ``below_m``" (one channel, unit scale: score = -(z - below_m))."""
    from tests.learn.synthetic_peg import fitted_model

    check = GoalCheck(terms=(Term(channel="z", center=below_m, scale=1.0, weight=-1.0,
                                   goal_low=-1.0, goal_high=0.0),),
                      intercept=0.0, trials=0, goal_trials=0, false_in=0, false_out=0,
                      cv_false_in=0, cv_false_out=0)
    return fitted_model(tmp_path).model_copy(update={"goal_check": check})


def test_the_verdict_is_the_sensed_goal_test_not_the_leaf(compiled, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    """With a sensed goal test the tree ends in success when it says in and never at a
    success leaf it does not confirm. Seed 5 inserts (free, free, blocked on the floor
    10 mm down; the first two end at -3 and -8 mm): a test "in below -9 mm" confirms the
    success leaf; one "in below -20 mm" does not, and the run fails, saying why, with the
    goal left out of the belief (the truth says inserted: a bad test makes a verdict that
    disagrees, which is why the shipped one is learned from the trials' truth)."""
    for below, success in ((-0.009, True), (-0.020, False)):
        (tmp_path / str(below)).mkdir()
        model = _with_goal_check(tmp_path / str(below), below)
        router = TreeRouter(compiled.task, nearest, observations=model)
        r = run_episode(compiled, 5, RunOptions(router=router)).result
        tree = r.summary()["tree"]
        assert r.success is success
        assert [e["goal_sensed"] for e in tree["elements"]] == [False, False, success]
        if not success:
            assert tree["failure"] == ("the tree reached a success leaf but the goal is "
                                       "not sensed")
            assert model.goal not in tree["elements"][-1]["belief"]


def test_an_element_at_the_bound_that_senses_the_goal_ends_in_success(
        compiled, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:  # type: ignore[no-untyped-def]
    """The element bound (runtime.tree.MAX_TREE_ELEMENTS) counts elements run without an
    end; an element whose end the goal test senses in is the end. Seed 5 inserts with
    its third element (the test "in below -9 mm"): with the bound at 3 the run succeeds,
    with the bound at 2 it fails at the bound, saying so (before, a peg sensed in by the
    30th element was a failure: 2 of 500 peg-tree runs)."""
    model = _with_goal_check(tmp_path, -0.009)
    for bound, success in ((3, True), (2, False)):
        monkeypatch.setattr("runtime.tree.MAX_TREE_ELEMENTS", bound)
        router = TreeRouter(compiled.task, nearest, observations=model)
        r = run_episode(compiled, 5, RunOptions(router=router)).result
        tree = r.summary()["tree"]
        assert r.success is success and len(tree["elements"]) == bound
        if not success:
            assert tree["failure"] == "the tree ran 2 elements without an end"
