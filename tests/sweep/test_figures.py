"""The report's figures, plots and markdown from hand-made summaries (no simulation), and
--vary applied to the task model."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

import dsl
from snapfit.sweep.figures import figures
from snapfit.sweep.plots import PLOTS, write_plots
from snapfit.sweep.report_md import exits_lines, report_markdown
from snapfit.sweep.vary import apply_vary, describe, far_beyond_notes, parse_vary
from tests.sweep.helpers import ESTOP_TASK


def _summary(seed: int, success: bool, seated: bool, snapped: bool, cycle_s: float,
             reason: str = "reached final state 'done'", abort: dict[str, Any] | None = None
             ) -> dict[str, Any]:
    out: dict[str, Any] = {
        "seed": seed, "success": success, "status": "succeeded" if success else "failed",
        "reason": reason, "cycle_time_s": cycle_s, "peak_force_n": 20.0 + seed,
        "peak_torque_nm": 0.5,
        "states": [{"name": "a", "t_start_s": 0.0, "t_end_s": 1.0, "exit": "x"},
                   {"name": "b", "t_start_s": 1.0, "t_end_s": cycle_s, "exit": "y"},
                   {"name": "a", "t_start_s": cycle_s, "t_end_s": cycle_s + 0.5, "exit": "z"}],
        "sim_truth": {"seated": seated, "snapped": snapped, "goal_reached": seated and snapped,
                      "z_u_true_m": 0.0, "peak_contact_force_n": 40.0 + seed},
        "sampled_uncertainties": {"z_u": 0.001},
    }
    if abort is not None:
        out["abort"] = abort
    return out


SUMMARIES = [
    _summary(3, True, True, True, 7.0),
    _summary(1, True, True, True, 8.0),
    _summary(2, True, False, True, 6.0),  # a lie: success, not seated
    _summary(0, False, False, False, 4.0, reason="entered 'failed' from 'y_search' on timeout"),
    _summary(4, False, True, True, 5.0, reason="max_force 61.3 N > 60 N in 'push'",
             abort={"limit": "max_force", "state": "push"}),
]


def test_figures_count_verdicts_against_truth() -> None:
    """Confusion, agreement and disagreeing seeds follow success == (seated and snapped);
    cycle statistics use the successful runs only; failures are counted by what ended them,
    a safety stop by its limit and state (not its measured value); time per state sums
    repeated visits; rows are in seed order."""
    f = figures(SUMMARIES)
    assert f["runs"] == 5 and f["success"] == 3 and f["truth_assembled"] == 3
    assert f["confusion"] == {"success": {"assembled": 2, "not_assembled": 1},
                              "failure": {"assembled": 1, "not_assembled": 1}}
    assert f["verdict_agrees_with_truth"] == 3 and f["disagreeing_seeds"] == [2, 4]
    assert f["cycle_time_s_median"] == 7.0 and f["cycle_time_s_max"] == 8.0
    assert f["cycle_time_s_p95"] == 7.9
    assert f["failure_reasons"] == {"entered 'failed' from 'y_search' on timeout": 1,
                                    "safety stop: max_force in 'push'": 1}
    assert f["peak_force_n_max"] == 24.0 and f["peak_contact_force_n_max"] == 44.0
    assert f["state_time_s_mean"]["a"] == 1.5
    assert [r["seed"] for r in f["rows"]] == [0, 1, 2, 3, 4]
    assert f["success_ci95"][0] < 0.6 < f["success_ci95"][1]


def _visits(*exits: tuple[str, str]) -> list[dict[str, Any]]:
    """State visits of 1 s each, one per (state, exit), in order."""
    return [{"name": n, "t_start_s": float(i), "t_end_s": i + 1.0, "exit": e}
            for i, (n, e) in enumerate(exits)]


SNAP = "Fz > 30 N and snap(model=\"m.json\") > 0.5"
PUSH_RUNS = [  # seed 1 and 3: the push ended on its fallback; seed 2 pushed twice (a re-try)
    dict(_summary(0, True, True, True, 3.0),
         states=_visits(("approach", "Fz > 5 N"), ("push", SNAP), ("done", "final"))),
    dict(_summary(1, True, True, True, 3.0),
         states=_visits(("approach", "Fz > 5 N"), ("push", "timeout 2 s"), ("done", "final"))),
    dict(_summary(2, True, True, True, 5.0),
         states=_visits(("approach", "Fz > 5 N"), ("push", "timeout 2 s"), ("back_off", "z > 1 mm"),
                        ("push", SNAP), ("done", "final"))),
    dict(_summary(3, False, False, False, 3.0, reason="max_force 61 N > 60 N in 'push'",
                  abort={"limit": "max_force", "state": "push"}),
         states=_visits(("approach", "Fz > 5 N"), ("push", "safety stop: max_force"))),
]


def test_figures_count_each_states_exits_over_every_visit() -> None:
    """state_exits counts, per state, the exit each visit took: a state re-tried in a loop
    counts every visit (the counts of a state add up to its visits); states in order of
    first entry, exits most frequent first (a tie in the order first taken)."""
    f = figures(list(reversed(PUSH_RUNS)))  # rows are put in seed order first
    assert f["state_exits"] == {
        "approach": {"Fz > 5 N": 4},
        "push": {SNAP: 2, "timeout 2 s": 2, "safety stop: max_force": 1},
        "done": {"final": 3},
        "back_off": {"z > 1 mm": 1},
    }
    assert list(f["state_exits"]["push"]) == [SNAP, "timeout 2 s", "safety stop: max_force"]
    visits = sum(len(s["states"]) for s in PUSH_RUNS)
    assert sum(n for c in f["state_exits"].values() for n in c.values()) == visits
    assert figures(SUMMARIES)["state_exits"] == {"a": {"x": 5, "z": 5}, "b": {"y": 5}}


def _report(runs: list[dict[str, Any]]) -> dict[str, Any]:
    return {"task": "t", "file": "t.task", "backend": "local processes", "workers": 2,
            "episodes_per_min": 10.0, "varied_uncertainties": {}, **figures(runs)}


def test_report_markdown_lists_the_states_with_more_than_one_exit() -> None:
    """report.md's exits section follows the time per state: a line per state that took
    more than one exit, with its visits and the counts (most frequent first); the states
    that always took the same exit by name in one line; with none that varied, only that."""
    md = report_markdown(_report(PUSH_RUNS), [])
    section = md[md.index("## Exits per state"):md.index("## Failure reasons")].splitlines()
    assert md.index("## Time per state") < md.index("## Exits per state")
    assert section == [
        "## Exits per state", "",
        "States left by more than one exit over the runs (every visit counts, a re-try each "
        "time), with how often each was taken:", "",
        f"- push (5 visits): `{SNAP}` 2, `timeout 2 s` 2, `safety stop: max_force` 1", "",
        "Every other state took the same exit on every visit: approach, done, back_off "
        "(`state_exits` in `report.json` names it).", ""]
    one_each = report_markdown(_report(PUSH_RUNS[:1]), [])
    assert ("## Exits per state\n\nEvery state took the same exit on every visit: approach, "
            "push, done (`state_exits` in `report.json` names it).\n") in one_each


def test_the_terminal_names_the_states_left_by_more_than_one_exit() -> None:
    """The sweep's output after its headline: a line per state that took more than one
    exit (a run that succeeded on a slower fallback showed only as a longer cycle time);
    none when every state took one exit."""
    assert exits_lines(_report(PUSH_RUNS)) == [
        f"exits of push over 5 visits: '{SNAP}' 2, 'timeout 2 s' 2, "
        "'safety stop: max_force' 1"]
    assert exits_lines(_report(PUSH_RUNS[:1])) == []


def test_report_markdown_and_plots_with_failures(tmp_path: Path) -> None:
    """With failed and disagreeing runs the markdown lists each disagreeing seed and the
    failure reasons, links every plot, and every plot is drawn."""
    report = {"task": "t", "file": "t.task", "backend": "local processes", "workers": 2,
              "episodes_per_min": 10.0, "varied_uncertainties": {"z_u": "3 mm"},
              **figures(SUMMARIES)}
    paths = write_plots(report, tmp_path)
    assert [p.name for p in paths] == list(PLOTS)
    assert all(p.stat().st_size > 1000 for p in paths)
    md = report_markdown(report, [p.name for p in paths])
    assert "- seed 2: verdict SUCCESS but truth: seated no, snapped yes" in md
    assert "- seed 4: verdict FAILED but truth: seated yes, snapped yes" in md
    assert "| 1 | safety stop: max_force in 'push' |" in md
    assert "- `z_u`: 3 mm" in md
    assert "![failures](failures.png)" in md


def test_vary_builds_a_new_task_and_leaves_the_loaded_one_alone() -> None:
    """apply_vary returns a modified copy of the frozen model: only the named uncertainty
    changes, the original task keeps its declared ranges."""
    task = dsl.load(ESTOP_TASK)
    before = dict(task.scene.uncertainties)
    varied = apply_vary(task, parse_vary(["z_u=uniform(-10 mm, 10 mm)",
                                          "box_yaw=normal(0 deg, 2 deg)"], task))
    assert varied.scene.uncertainties["z_u"].params_si == (-0.01, 0.01)
    assert varied.scene.uncertainties["box_yaw"].kind == "normal"
    assert varied.scene.uncertainties["box_x"] == before["box_x"]
    assert task.scene.uncertainties == before
    assert describe(varied.scene.uncertainties["z_u"]) == "uniform(-10 mm, 10 mm)"
    assert varied.states == task.states


def test_figures_of_a_tree_give_the_mean_number_of_elements() -> None:
    """Runs of a task sequence tree (a `tree` in their summaries) report how many
    elements they took on average; a plain state machine's figures have no such key."""
    runs = [dict(_summary(s, True, True, True, 5.0), tree={"n_elements": n, "elements": []})
            for s, n in ((0, 3), (1, 1), (2, 2))]
    assert figures(runs)["tree_elements_mean"] == 2.0
    assert "tree_elements_mean" not in figures(SUMMARIES)


@pytest.mark.parametrize(("vary", "noted"), [
    # The README's robustness and estimator studies: twice the declared reach, no note.
    (["box_x=uniform(-5 mm, 5 mm)", "box_yaw=uniform(-4 deg, 4 deg)",
      "z_u=uniform(-10 mm, 10 mm)"], []),
    (["z_u=normal(0 mm, 8 mm)"], []),  # 24 mm, 4.8x the declared 5 mm
    (["z_u=uniform(-50 mm, 50 mm)"], ["z_u"]),  # 10x: a digit off
    (["z_u=normal(0 mm, 9 mm)", "box_x=3 cm"], ["z_u", "box_x"]),  # 27 mm; 30 mm, 10x
])
def test_a_range_far_beyond_the_declared_one_gets_a_note(vary: list[str],
                                                         noted: list[str]) -> None:
    """far_beyond_notes: a note for each override reaching more than FAR_BEYOND times the
    declared range's reach from its centre, naming the override and the declared range."""
    task = dsl.load(ESTOP_TASK)
    notes = far_beyond_notes(parse_vary(vary, task), task)
    assert [n.split(":")[1].split()[-1] for n in notes] == noted
    if "z_u" in noted and vary == ["z_u=uniform(-50 mm, 50 mm)"]:
        assert notes == ["note: --vary z_u: uniform(-50 mm, 50 mm) reaches 50 mm from the "
                         "declared range's centre, 10 times as far as the declared "
                         "uniform(-5 mm, 5 mm); it runs as given (if that was not meant, "
                         "check the unit and the digits)"]
