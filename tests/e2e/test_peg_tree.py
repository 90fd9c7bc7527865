"""End to end: tasks/peg_in_hole.task, the designed task sequence tree, run against the
peg scene's real contacts with its shipped observation model (tasks/models/), and the
pieces it is joined from agreeing with each other: the task's elements are the ones the
preparatory trials ran, and the runtime's belief is the model's own arithmetic."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import dsl
from dsl import observation_model as om
from dsl.tree_lowering import element_state, lower_tree
from runtime.run_options import RunOptions
from runtime.tree import LIKELY_WRONG_P
from runtime.tree_sensing import CHANNELS
from sim.peg_regions import PartPoses, possible
from snapfit.cli import main
from snapfit.pose_sense import pose_sense
from snapfit.prepare.elements import ELEMENTS
from snapfit.prepare.elements import element_state as trial_state
from snapfit.report import timeline_text
from snapfit.runner import compile_for_scene, run_episode
from snapfit.tree_wiring import observation_model
from tests.paths import beside_task_models

ROOT = Path(__file__).resolve().parents[2]
PEG_TREE = ROOT / "tasks" / "peg_in_hole.task"


@pytest.fixture(scope="module")
def task() -> dsl.Task:
    return dsl.load(PEG_TREE)


def _header(path: Path) -> str:
    text = path.read_text(encoding="utf-8")
    return text[:text.index("# --- The five task elements")]


def test_the_tasks_elements_are_the_ones_the_trials_ran(task: dsl.Task) -> None:
    """Each of the task's five elements, written out as the tree runs it, has the same
    constraints and the same exit conditions as the plain state the preparatory trials
    ran (snapfit/prepare/elements.py): the observation model describes these elements."""
    lowered = lower_tree(task)
    for name, el in ELEMENTS.items():
        text = _header(PEG_TREE) + trial_state(el, "trial", "done") + (
            "state approach:\n    hold x y z phi psi theta\n"
            "    until time_in_state > 0.1 s -> trial\n")
        trial = dsl.load_text(text, "t.task",
                              "task").states["trial"]
        ours = lowered.states[element_state(name)]
        assert ours.constraints == trial.constraints, name
        conditions = [t.condition.to_text() for t in ours.transitions]
        theirs = [t.condition.to_text() for t in trial.transitions]
        theirs.append(f"time_in_state > {el.timeout_s:g} s")  # its time bound, as a stop
        assert sorted(conditions) == sorted(theirs), name


@pytest.mark.parametrize("seed", [0, 1])
def test_the_designed_tree_runs_and_its_verdict_agrees_with_the_truth(
        task: dsl.Task, seed: int) -> None:
    """Two seeds of the shipped tree: the run ends, its verdict agrees with the ground
    truth (inserted), every element's record has the model's feature names and one of the
    model's labels for that element, and every believed (not doubted) label moved the
    belief within the states dsl.observation_model.update_belief gives from the belief
    before (the kinematic sense, snapfit.pose_sense, only takes states away); the truth
    at the end is in its region at the true part pose (sim.peg_regions). The text `run`
    prints has a line per element record, with its label."""
    model = observation_model(task)
    sense = pose_sense(task)
    assert sense is not None
    report = run_episode(compile_for_scene(task), seed, RunOptions())
    assert report.success == report.sim_truth["inserted"], report.result.reason
    records = report.result.summary()["tree"]["elements"]
    assert records
    # What `run` prints: after the state table, a line per element with its label.
    table = timeline_text(report).split("\nelement ", 1)[1].split("\n\n", 1)[0].splitlines()
    assert [ln.split()[:1] + ln.split()[4:5] for ln in table[1:]] == [
        [r["element"], r["label"]] for r in records]
    true = {k: np.array([v]) for k, v in report.sampled.items()}
    end = records[-1]["end"]
    assert possible(sense.regions[report.sim_truth["contact_state"]], end["y"], end["z"],
                    end["theta"], PartPoses(true["part_y"], true["part_z"],
                                            true["part_theta"]), sense.shape.peg_radius_m)[0]
    belief = dict(task.tree.initial_belief) if task.tree else {}
    for r in records:
        el = model.element(r["element"])
        assert r["label"] in el.labels
        assert set(r["features"]) == {f"{s}({c})" for c in CHANNELS for s in om.STATISTICS}
        if r["label_trust"] >= LIKELY_WRONG_P:
            known = {s: p for s, p in belief.items() if s in el.initial_states or s == model.goal}
            total = sum(known.values())
            want = om.update_belief(el, {s: p / total for s, p in known.items()}, r["label"],
                                    0.0, model.goal)
            assert set(r["belief"]) <= set(want), (r["belief"], want)
        belief = r["belief"]


def test_the_rim_passing_a_chamfers_foot_does_not_spike_the_unfiltered_force(
        task: dsl.Task) -> None:
    """Seed 215: the first Downward lands the peg's rim on the right chamfer, which it
    slides down to the chamfer's foot (a box's vertex). With MuJoCo's default convex
    tolerance (1e-6 m) the penetration there did not converge and one step's contact,
    0.24 mm deep and pointing straight down, read 82 N on the unfiltered wrist force: a
    raw-force safety stop. At sim.physics.CCD_TOLERANCE_M the rim passes the foot and the
    run's unfiltered peak is the floor's impact, under the task's 60 N limit."""
    report = run_episode(compile_for_scene(task), 215, RunOptions())
    summary = report.result.summary()
    assert "max_raw_force" not in (report.result.reason or ""), report.result.reason
    assert summary["peak_raw_force_n"] < 60.0
    assert report.success and report.sim_truth["inserted"]


def test_a_belief_only_on_states_no_element_was_tried_from_restarts(task: dsl.Task) -> None:
    """Seed 153: a CCW whose label moves the belief only to ``unlisted`` (a contact set the
    table does not list, from which no element was tried) gave the re-planner nothing to
    plan from, and the run failed on the designer's failure leaf with the peg 0.4 mm from
    the slot's centre. Such a belief now restarts from the pose (the part where the
    elements before measured it) over the states the model knows; the run inserts."""
    report = run_episode(compile_for_scene(task), 153, RunOptions())
    records = report.result.summary()["tree"]["elements"]
    model = observation_model(task)
    known = {model.goal} | {s for el in model.elements.values() for s in el.initial_states}
    assert all(set(r["belief"]) & known for r in records), [r["belief"] for r in records]
    assert report.success and report.sim_truth["inserted"], report.result.reason


def test_a_run_going_round_a_cycle_re_plans_avoiding_it(task: dsl.Task) -> None:
    """Seed 131 (the part 1.85 mm to -y): Left ends against the left chamfer and Right
    carries the peg back over the slot to the right rim, again and again, until the
    element bound (runtime.tree_cycles). The second time Left ends where it did, with the
    same label, the router re-plans avoiding Right (``replan_reason`` ``cycle``); the
    designer's next best (Downward) starts the way in, and the run inserts."""
    report = run_episode(compile_for_scene(task), 131, RunOptions())
    records = report.result.summary()["tree"]["elements"]
    at = next(i for i, r in enumerate(records) if r.get("replan_reason") == "cycle")
    assert [r["element"] for r in records[at - 2:at + 1]] == ["Left", "Right", "Left"]
    assert records[at + 1]["element"] != "Right"
    assert report.success and report.sim_truth["inserted"], report.result.reason


def test_the_runtimes_features_are_the_trials_features(task: dsl.Task) -> None:
    """The classifier sees what the trials recorded: the same sampling rule (every
    sample-period-th tick counted back from the tick that stopped the element)."""
    time_s = np.arange(0.0, 0.1005, 0.001)
    x = np.arange(time_s.size, dtype=float)
    got = om.element_samples(time_s, x, 0.0105, 0.05, 5)
    assert got[-1] == 50 and np.all(np.diff(got) == 5) and got[0] == 15


def test_an_unreadable_observation_model_is_bad_input(tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    """A damaged model the tree names: check and run exit 2, naming the tree's line and
    the model's defect, no traceback."""
    (tmp_path / "models").mkdir()
    model = json.loads((ROOT / "tasks" / "models" / "peg_observation.json").read_text())
    model["version"] = 99
    (tmp_path / "models" / "peg_observation.json").write_text(json.dumps(model))
    copy = tmp_path / "peg_in_hole.task"
    copy.write_text(PEG_TREE.read_text())
    assert main(["check", str(copy)]) == 2
    err = capsys.readouterr().err
    assert "the observation model is unusable" in err and "version 99" in err
    assert f"{copy}:" in err and "Traceback" not in err


@pytest.mark.parametrize(("edit", "says"), [
    (lambda m: m["initial_belief"].update(S4=float("nan")),
     "initial_belief.S4: NaN is not a finite number"),
    (lambda m: m.update(version=True), "observation model version true is not supported"),
    # check said ok, design refused it, and the tree's run failed
    (lambda m: m.update(goal="abc"), "goal: no trial reached 'abc'; a tree needs trials"),
    (lambda m: m["elements"]["Downward"]["transitions"][0]["label_counts"].update(c3=-13),
     "elements.Downward.transitions.0.label_counts.c3: -13 is less than 0; it must be "
     ">= 0"),
])
def test_a_model_defect_is_bad_input_with_its_key_path(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], edit: Any, says: str) -> None:
    """check passed each (and run ran the tree on it): now exit 2, the file and key named."""
    (tmp_path / "models").mkdir()
    model = json.loads((ROOT / "tasks" / "models" / "peg_observation.json").read_text())
    edit(model)
    (tmp_path / "models" / "peg_observation.json").write_text(json.dumps(model))
    copy = tmp_path / "peg_in_hole.task"
    copy.write_text(PEG_TREE.read_text())
    assert main(["check", str(copy)]) == 2
    err = capsys.readouterr().err
    assert f"{tmp_path / 'models' / 'peg_observation.json'}: {says}" in err, err
    assert "Traceback" not in err


def test_a_branch_label_the_model_lacks_is_bad_input_at_its_line(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A misspelt label was a branch never taken, and check said ok: now check and run
    exit 2 at the label's line and column, before any physics."""
    text = PEG_TREE.read_text()
    old = "        c1 -> Downward:\n            c2 -> success"
    assert old in text
    copy = beside_task_models(tmp_path) / "peg_in_hole.task"
    copy.write_text(text.replace(old, "        c1 -> Downward:\n            c22 -> success", 1))
    line = text[:text.index(old)].count("\n") + 2
    for command in (["check", str(copy)], ["run", str(copy), "--out", str(tmp_path / "r")]):
        assert main(command) == 2
        err = capsys.readouterr().err
        assert f"{copy}:{line}:13: error: unknown label 'c22' of Downward (did you mean " \
               "'c2'?)" in err, err
        assert "Traceback" not in err
    assert not (tmp_path / "r").exists() or not any((tmp_path / "r").iterdir())


@pytest.mark.parametrize("weights", [(1.0, 1.0), (0.0, 1.0)])
def test_every_designed_element_node_has_a_branch(weights: tuple[float, float]) -> None:
    """On the shipped model (many small labels) the designer may find every label of a
    node below the pruning probability; it keeps the likeliest one, so every element
    node has a branch (a node without one cannot be written as a tree section) and the
    tree's text parses."""
    from learn.tree_design import Weights, design

    model = om.load(ROOT / "tasks" / "models" / "peg_observation.json")
    root, _ = design(model, {"S0": 1.0}, 8, Weights(*weights))
    todo = [root]
    while todo:
        node = todo.pop()
        if node.element is not None:
            assert node.branches, node.belief
            todo.extend(child for _, child in node.branches.values())


def test_a_likely_wrong_label_widens_the_belief_and_re_plans(task: dsl.Task) -> None:
    """From S9 (free in the slot) Downward reaches the floor; a label the trials from S9
    never showed has probability 0 there: the router takes it as likely wrong, updates
    from the prior widened by DOUBT_SPREAD (so the label's own evidence places the peg),
    and asks the re-plan hook, marking the record 'doubt' when the label had a branch."""
    from runtime.tree import DOUBT_SPREAD, TreeRouter

    model = observation_model(task)
    el = model.element("Downward")
    from_s9 = om.predict(el, {"S9": 1.0})
    wrong = next(lab for lab in el.labels if lab not in from_s9)
    asked: list[dict[str, float]] = []

    def hook(belief, _records, _avoid):  # type: ignore[no-untyped-def]
        asked.append(dict(belief))
        return task.tree.root if task.tree else None

    router = TreeRouter(task, lambda e, s: wrong, replan=hook, observations=model)
    router.belief = {"S9": 1.0}
    assert router._track("Downward", wrong, {}) == 0.0
    widened = {s: DOUBT_SPREAD / len(el.initial_states) for s in el.initial_states}
    widened["S9"] += 1.0 - DOUBT_SPREAD
    assert router.belief == pytest.approx(om.update_belief(el, widened, wrong, 0.0, model.goal))
    router.label, router.p_label = wrong, 0.0
    router.records = [{"element": "Downward"}]
    router.node = task.tree.root.model_copy(update={"branches": {wrong: task.tree.root}}) \
        if task.tree else router.node
    router._branch()
    assert asked == [router.belief] and router.records[-1]["replan_reason"] == "doubt"


def test_the_fixed_sequence_baseline_is_the_same_task_without_branches(task: dsl.Task) -> None:
    """docs/peg_fixed_sequence.task (the baseline of docs/peg_tree.md) has the tree task's
    scene and elements, and runs the sequence chosen there with the tree's rest."""
    fixed = dsl.load(ROOT / "docs" / "peg_fixed_sequence.task")
    assert fixed.elements == task.elements and fixed.scene == task.scene
    runs = [fixed.states[f"e{k}"].run for k in range(1, 7)]
    assert [r.element for r in runs if r is not None] == [
        "Downward", "Right", "Left", "CW", "Right", "Downward"]


def test_explain_names_the_tree_as_what_runs_its_elements(
        capsys: pytest.CaptureFixture[str]) -> None:
    """``explain`` lists, per element, what runs it: in the shipped tree task no state
    does, the tree does (it said 'no state', a new-user review found)."""
    assert main(["explain", str(PEG_TREE)]) == 0
    out = capsys.readouterr().out
    assert out.count("run by: the tree") == 5 and "run by: no state" not in out
