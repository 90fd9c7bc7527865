"""``assembly-run learn snap`` given what it cannot use (on synthetic sweep folders): each is
exit 2 with what is wrong and what would be right, never a figure of nothing."""

from __future__ import annotations

from pathlib import Path

import pytest

from learn.snap import learn_from_sweep
from snapfit.cli import main
from tests.learn.synthetic import synthetic_run, write_manifest, write_run


@pytest.fixture
def sweep(tmp_path: Path) -> Path:
    """Four runs, each with a true snap, in the states push and done."""
    folder = tmp_path / "sweep"
    for s in range(4):
        write_run(folder, synthetic_run(s, 0.4 + 0.05 * s))
    return folder


@pytest.fixture
def model(sweep: Path, tmp_path: Path) -> Path:
    path = tmp_path / "snap.json"
    learn_from_sweep(sweep).save(path)
    return path


def _evaluate(model: Path, sweep: Path, *more: str) -> list[str]:
    return ["learn", "snap", "--evaluate", str(model), "--from", str(sweep), *more]


@pytest.mark.parametrize(("states", "says"), [
    # Each reported "detection rate 0.0 (0/4 snaps)", exit 0: the state was watched for no tick.
    ("push,dnoe", "unknown state 'dnoe' (did you mean 'done'?); the task's states are push, "
                  "done"),
    ("foo", "unknown state 'foo'; the task's states are push, done"),
    ("pusj,foo", "unknown states 'pusj' (did you mean 'push'?), 'foo'; the task's states"),
])
def test_an_unknown_watched_state_is_refused_with_the_tasks_states(
        model: Path, sweep: Path, capsys: pytest.CaptureFixture[str], states: str,
        says: str) -> None:
    assert main(_evaluate(model, sweep, "--states", states)) == 2
    err = capsys.readouterr().err
    assert f"learn snap --states: {says}" in err, err
    assert "Traceback" not in err


def test_blanks_around_a_comma_are_stripped(model: Path, sweep: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    """``"push, done"`` watched ' done', no state, and said nothing."""
    assert main(_evaluate(model, sweep, "--states", " push , done", "--json")) == 0
    assert '"watched_states": [\n  "push",\n  "done"\n ]' in capsys.readouterr().out


@pytest.mark.parametrize("states", ["push,,done", "", "push,"])
def test_an_empty_state_name_is_refused(model: Path, sweep: Path,
                                        capsys: pytest.CaptureFixture[str], states: str) -> None:
    with pytest.raises(SystemExit) as info:
        main(_evaluate(model, sweep, "--states", states))
    assert info.value.code == 2
    assert "has an empty name; give state names separated by commas" in capsys.readouterr().err


def test_a_sweep_with_no_true_snap_has_no_detection_rate_and_says_why(
        model: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A peg-in-hole sweep has no snap: the text said 'detection rate None (0/0 snaps)'."""
    quiet = tmp_path / "quiet"
    for s in range(2):
        write_run(quiet, synthetic_run(s, None))
    assert main(_evaluate(model, quiet, "--states", "push")) == 0
    out, err = capsys.readouterr()
    assert out.startswith("detection rate n/a (0/0 snaps), 0 false alarm(s) in ")
    assert "None" not in out
    assert f"note: no run of {quiet} has a true snap" in err
    assert main(_evaluate(model, quiet, "--states", "push", "--json")) == 0
    assert '"detection_rate": null' in capsys.readouterr().out


def test_watched_states_the_runs_never_entered_are_named(
        model: Path, sweep: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """'done' is a state of the task, but no run spent a tick in it: 0.0 min watched."""
    assert main(_evaluate(model, sweep, "--states", "done")) == 0
    out, err = capsys.readouterr()
    assert out.startswith("detection rate 0.0 (0/4 snaps), 0 false alarm(s) in 0.0 min")
    assert (f"note: no run of {sweep} spent a tick in the watched states (done), so nothing "
            "was tested" in err)


@pytest.mark.parametrize(("more", "says"), [
    # --evaluate wrote no X, and a fit with --json printed no JSON: each said nothing.
    (["--out", "x.json"], "learn snap: --out is an option of fitting (learn snap --from SWEEP "
     "--out MODEL.json), not of --evaluate, which measures MODEL and writes no model: leave "
     "out --out, or leave out --evaluate to fit"),
    (["--cov", "full", "--p", "0.9"], "learn snap: --cov and --p are options of fitting"),
])
def test_a_fitting_option_with_evaluate_is_refused(model: Path, sweep: Path,
                                                   capsys: pytest.CaptureFixture[str],
                                                   more: list[str], says: str) -> None:
    assert main(_evaluate(model, sweep, *more)) == 2
    assert says in capsys.readouterr().err
    assert not (Path.cwd() / "x.json").exists()


@pytest.mark.parametrize(("more", "says"), [
    (["--json"], "learn snap: --json is an option of --evaluate (learn snap --evaluate MODEL "
     "--from SWEEP), not of fitting, which writes MODEL.json and prints no evaluation: give "
     "--evaluate MODEL, or leave out --json"),
    (["--plot", "p.png", "--states", "push"], "learn snap: --states and --plot are options "
     "of --evaluate"),
])
def test_an_evaluating_option_when_fitting_is_refused(sweep: Path, tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str],
                                                     more: list[str], says: str) -> None:
    out = tmp_path / "new.json"
    assert main(["learn", "snap", "--from", str(sweep), "--out", str(out), *more]) == 2
    assert says in capsys.readouterr().err
    assert not out.exists()


def test_each_mode_runs_with_its_own_options(model: Path, sweep: Path, tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "new.json"
    assert main(["learn", "snap", "--from", str(sweep), "--out", str(out), "--cov", "band",
                 "--p", "0.999"]) == 0
    assert main(_evaluate(out, sweep, "--states", "push", "--json")) == 0
    assert '"detection_rate": 1.0' in capsys.readouterr().out


def test_evaluating_on_another_tasks_sweep_says_so(model: Path, tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    other = tmp_path / "other"
    write_manifest(other, task="estop_button", source="task estop_button\n")
    for s in range(2):
        write_run(other, synthetic_run(s, 0.5))
    assert main(_evaluate(model, other, "--states", "push")) == 0
    assert ("note: the model was learned on the task 'synthetic', the sweep ran "
            "'estop_button': these figures measure it on another task's runs"
            in capsys.readouterr().err)


def test_the_seeds_of_an_interrupted_sweep_with_no_run_are_named(
        model: Path, sweep: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """sweep.json asks for 8 seeds, 4 have a run (a sweep stopped before the rest): the fit
    and the evaluation use the 4, and a note says so with the command that finishes the
    sweep, as learn approach's does (learn snap said nothing); all 8 there: no note."""
    import json

    from learn.sweep_manifest import MANIFEST

    meta = json.loads((sweep / MANIFEST).read_text())
    (sweep / MANIFEST).write_text(json.dumps({**meta, "seeds": list(range(8))}))
    note = ("note: 4 of the sweep's 8 seeds have no run under runs/ (the sweep was stopped "
            "before them, or their folders were moved out): {}; for all of them, finish the "
            f"sweep with 'assembly-run sweep --resume {sweep}' and {{}}")
    capsys.readouterr()
    assert main(["learn", "snap", "--from", str(sweep), "--out", str(tmp_path / "m.json")]) == 0
    assert note.format("the model is fitted on the runs there are", "learn again") in \
        capsys.readouterr().err
    assert main(_evaluate(model, sweep, "--states", "push")) == 0
    assert note.format("the figures are of the other 4 runs", "evaluate again") in \
        capsys.readouterr().err
    (sweep / MANIFEST).write_text(json.dumps({**meta, "seeds": list(range(4))}))
    assert main(_evaluate(model, sweep, "--states", "push")) == 0
    assert "have no run" not in capsys.readouterr().err
