"""End to end on the peg-in-hole scene: tasks/peg_downward.task runs Downward from S0 with
the arm's real contacts and wrist sensor, without safety stops, and the ground truth names
where it left the peg; bad scene parameters are bad input."""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from runtime.run_options import RunOptions
from runtime.run_result import Status
from sim import PEG_CONTACT_STATES
from snapfit.cli import main
from snapfit.peg_survey import survey
from snapfit.runner import compile_for_scene, run_episode

ROOT = Path(__file__).resolve().parents[2]
PEG = ROOT / "tasks" / "peg_downward.task"
LISTED = {s.id for s in PEG_CONTACT_STATES}


@pytest.fixture(scope="module")
def compiled():  # type: ignore[no-untyped-def]
    return compile_for_scene(dsl.load(PEG))


@pytest.mark.parametrize("seed", [0, 1, 2, 5])
def test_downward_from_s0_completes_without_safety_stops(compiled, seed: int) -> None:  # type: ignore[no-untyped-def]
    """approach -> settle -> downward -> done; Downward (the task element the state runs)
    ends on its step or a threshold, and the visit says which; the peak force stays under
    the limit; the end state is one of the table's."""
    report = run_episode(compiled, seed, RunOptions())
    r = report.result
    assert r.status is Status.SUCCEEDED, r.reason
    assert [v.name for v in r.states] == ["approach", "settle", "downward", "rest", "done"]
    down = r.states[2]
    assert down.exit in ("travel(z) < -down_step", "Fz > stop_force", "abs(Fy) > stop_force",
                         "abs(Mtheta) > stop_moment")
    assert down.element == "Downward"
    assert down.element_end == ("step" if down.exit.startswith("travel") else "threshold")
    assert r.peak_force_n < compiled.task.robot.limits.max_force_n
    t = report.sim_truth
    assert t["contact_state"] in LISTED
    assert not t["inserted"]  # one 5 mm step from 2 mm above cannot reach a 10 mm floor


def test_the_end_state_follows_the_sampled_part_position() -> None:
    """Over 8 seeds the end states differ, and they agree with where the part was: the
    peg ends inside the slot (S9..S17) only if the part's y offset was within the capture
    range of clearance/2 + chamfer (0.7 mm), and on the left side (odd states S1..S7)
    only if the part was to the right (part_y > 0: the peg is left of the hole)."""
    result = survey(PEG, list(range(8)), workers=1)
    states = {r["sim_truth"]["contact_state"] for r in result["rows"]}
    assert len(states) >= 2 and states <= LISTED
    for row in result["rows"]:
        sid, dy = row["sim_truth"]["contact_state"], row["sampled_uncertainties"]["part_y"]
        n = int(sid[1:])
        if 9 <= n <= 17:
            assert abs(dy) < 0.0007 + 0.0001, row
        elif 1 <= n <= 8:
            assert (n % 2 == 1) == (dy > 0), row


def _three_downwards(tmp_path: Path) -> Path:
    """tasks/peg_downward.task with its Downward state run three times in a row."""
    text = PEG.read_text(encoding="utf-8")
    start, end = text.index('state downward "'), text.index("# Downward stops at the tick")
    block = text[start:end]
    out = text[:start] + block.replace("-> rest", "-> downward2") + text[end:]
    for k, after in ((2, "downward3"), (3, "rest")):
        out += "\n" + block.replace('state downward "', f'state downward{k} "').replace(
            "-> rest", f"-> {after}")
    path = tmp_path / "three_downwards.task"
    path.write_text(out, encoding="utf-8")
    return path


@pytest.mark.parametrize(("seed", "ends"), [(5, {"S18"}), (1, {"S2", "S4", "S6"})])
def test_repeated_downward_inserts_within_the_capture_range_only(
        tmp_path: Path, seed: int, ends: set[str]) -> None:
    """Three Downward steps with the arm's real contacts: seed 5 (part 0.03 mm off) ends
    on the slot's floor, recognised as the goal S18; seed 1 (1.4 mm off) stays on the top
    right of the opening (S2, S4 or S6), however often it pushes: it needs a sideways
    element."""
    task = dsl.load(_three_downwards(tmp_path))
    report = run_episode(compile_for_scene(task), seed, RunOptions())
    assert report.result.status is Status.SUCCEEDED, report.result.reason
    assert report.sim_truth["contact_state"] in ends
    assert report.sim_truth["inserted"] == (ends == {"S18"})


def test_impossible_scene_dimensions_are_bad_input(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    """clearance_mm=0 and an unknown parameter: exit 2 with the reason, no traceback."""
    text = PEG.read_text(encoding="utf-8")
    bad = tmp_path / "bad.task"
    bad.write_text(text.replace("clearance_mm=0.4", "clearance_mm=0"), encoding="utf-8")
    assert main(["check", str(bad)]) == 2
    assert "clearance must be above 0" in capsys.readouterr().err
    bad.write_text(text.replace("clearance_mm=0.4", "clearance=0.4"), encoding="utf-8")
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "scene 'peg_in_hole' has no parameter 'clearance'" in err
    assert "clearance_mm" in err
    bad.write_text(text.replace("uncertain part_z", "uncertain part_x"), encoding="utf-8")
    assert main(["check", str(bad)]) == 2
    assert "it varies part_y, part_z, part_theta" in capsys.readouterr().err
    bad.write_text(text.replace("part_theta uniform(-1 deg, 1 deg)",
                                "part_theta uniform(-1 mm, 1 mm)"), encoding="utf-8")
    assert main(["check", str(bad)]) == 2
    assert "uncertainty 'part_theta' must be an angle" in capsys.readouterr().err


def test_the_survey_refuses_a_task_of_another_scene(capsys: pytest.CaptureFixture[str]) -> None:
    """The survey counts peg contact states: an e-stop task is bad input (exit 2)."""
    from snapfit.peg_survey import main as survey_main

    assert survey_main([str(ROOT / "tasks" / "estop_button.task"), "--seeds", "1"]) == 2
    assert "this task's scene is 'estop_box'" in capsys.readouterr().err
