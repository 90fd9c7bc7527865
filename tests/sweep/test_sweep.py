"""assembly-run sweep: the folder and report it writes, the exit rule, resume, Dask.

Short sweeps (2-4 seeds; an e-stop episode takes 1-2 s of wall time here).
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from snapfit.cli import main
from snapfit.sweep.figures import wilson_ci95
from tests.interrupt import popen_interruptible
from tests.sweep.helpers import ESTOP_TASK, ROOT, lying_task, only_folder, report_of, untimed

REPORT_KEYS = ("runs", "success", "success_rate", "success_ci95", "verdict_agrees_with_truth",
               "confusion", "cycle_time_s_median", "cycle_time_s_p95", "peak_force_n_max",
               "peak_contact_force_n_max", "episodes_per_min", "workers", "rows",
               "varied_uncertainties", "disagreeing_seeds", "failure_reasons",
               "state_time_s_mean", "state_exits")


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory: pytest.TempPathFactory) -> tuple[int, dict[str, Any], Path]:
    """Seeds 0 and 1 of the shipped task on two local processes, with --json."""
    out = tmp_path_factory.mktemp("local")
    proc = subprocess.run([sys.executable, "-m", "snapfit.cli", "sweep", str(ESTOP_TASK),
                           "--seeds", "2", "--workers", "2", "--out", str(out), "--json"],
                          capture_output=True, text=True, cwd=ROOT, check=False, timeout=300)
    assert "Traceback" not in proc.stderr, proc.stderr
    return proc.returncode, {"stdout": json.loads(proc.stdout), "stderr": proc.stderr}, out


def _sweep_with_a_run_stored(out: Path, *args: str, new_session: bool = False,
                             why: str = "interrupted") -> subprocess.Popen[str]:
    """A sweep of ESTOP_TASK in a child process (SIGINT as a terminal gives it), returned
    once its first summary is stored (240 s at most); it must not have ended before then."""
    proc = popen_interruptible([sys.executable, "-m", "snapfit.cli", "sweep", str(ESTOP_TASK),
                                *args, "--out", str(out)], cwd=ROOT,
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               start_new_session=new_session)
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline and not list(out.glob("*/runs/*/summary.json")):
        assert proc.poll() is None, f"the sweep ended before it could be {why}"
        time.sleep(0.05)
    return proc


def test_a_clean_sweep_exits_0_and_writes_its_folder(
        local_sweep: tuple[int, dict[str, Any], Path]) -> None:
    """Every run succeeded and agrees with the truth: exit 0; the new folder holds the
    manifest, each seed's summary (no trace without --traces), report.json equal to the
    printed JSON, report.md stating the agreement rule, and every plot."""
    code, printed, out = local_sweep
    assert code == 0
    folder = only_folder(out)
    assert folder.name.startswith("estop_button-sweep-")
    report = report_of(folder)
    assert report == printed["stdout"]
    for key in REPORT_KEYS:
        assert key in report, key
    assert report["runs"] == 2 and report["success"] == 2
    assert report["verdict_agrees_with_truth"] == 2 and report["disagreeing_seeds"] == []
    assert report["confusion"] == {"success": {"assembled": 2, "not_assembled": 0},
                                   "failure": {"assembled": 0, "not_assembled": 0}}
    assert report["workers"] == 2 and report["episodes_per_min"] > 0
    for seed in (0, 1):
        run = folder / "runs" / str(seed)
        assert sorted(p.name for p in run.iterdir()) == ["summary.json"]
        summary = json.loads((run / "summary.json").read_text())
        assert summary["seed"] == seed and summary["sim_truth"]["peak_contact_force_n"] > 0
    assert [r["seed"] for r in report["rows"]] == [0, 1]
    row = report["rows"][0]
    assert row["peak_contact_force_n"] == summary_of(folder, 0)["sim_truth"][
        "peak_contact_force_n"]
    # The true contact force is the unfiltered truth; the report keeps both.
    assert report["peak_contact_force_n_max"] == round(max(r["peak_contact_force_n"]
                                                           for r in report["rows"]), 2)
    assert set(row["state_time_s"]) >= {"approach", "push", "done"}
    md = (folder / "report.md").read_text()
    assert "success` equals the simulator's `sim_truth.goal_reached`" in md
    assert "Every verdict agrees with the truth." in md
    for png in ("success", "confusion", "cycle_time", "forces", "state_times", "failures"):
        assert f"({png}.png)" in md
        assert (folder / f"{png}.png").stat().st_size > 1000
    manifest = json.loads((folder / "sweep.json").read_text())
    assert manifest["seeds"] == [0, 1] and manifest["source"] == ESTOP_TASK.read_text()


def summary_of(folder: Path, seed: int) -> dict[str, Any]:
    data: dict[str, Any] = json.loads((folder / "runs" / str(seed) / "summary.json").read_text())
    return data


def test_progress_bar_on_stderr(local_sweep: tuple[int, dict[str, Any], Path]) -> None:
    """The bar goes to stderr (stdout is the JSON): runs done of total, successes so far."""
    _, printed, _ = local_sweep
    assert "2/2" in printed["stderr"] and "success 2/2" in printed["stderr"]


def test_a_sweeps_exit_counts_add_up_to_its_visits(tmp_path: Path) -> None:
    """Three seeds of the shipped task: report.json's state_exits counts, per state, the
    exit of every visit the summaries hold (each exit as the summary words it), and
    report.md has the exits section after the time per state."""
    assert main(["sweep", str(ESTOP_TASK), "--seeds", "3", "--workers", "2",
                 "--out", str(tmp_path)]) == 0
    folder = only_folder(tmp_path)
    exits = report_of(folder)["state_exits"]
    visits: dict[str, list[str]] = {}
    for seed in (0, 1, 2):
        for v in summary_of(folder, seed)["states"]:
            visits.setdefault(v["name"], []).append(v["exit"])
    assert list(exits) == list(visits)
    for state, taken in visits.items():
        assert sum(exits[state].values()) == len(taken), state
        assert exits[state] == {e: taken.count(e) for e in set(taken)}, state
    assert exits["done"] == {"final": 3}
    md = (folder / "report.md").read_text()
    assert md.index("## Time per state") < md.index("## Exits per state") < md.index(
        "## Failure reasons")


def test_wilson_interval_matches_the_closed_form() -> None:
    """success_ci95 is the Wilson score interval (checked against its formula)."""
    z = 1.959963984540054
    for k, n in ((2, 2), (19, 20), (0, 5), (37, 40)):
        p = k / n
        centre = (p + z * z / (2 * n)) / (1 + z * z / n)
        half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
        lo, hi = wilson_ci95(k, n)
        assert abs(lo - max(0.0, centre - half)) < 1e-4 and abs(hi - min(1.0, centre + half)) < 1e-4


def test_a_disagreeing_verdict_exits_1_and_is_listed_by_seed(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Every run reports SUCCESS but the switch is not assembled: exit 1 (not 0, though all
    'succeeded'), each disagreeing seed named in the text and in the report."""
    task = lying_task(tmp_path)
    code = main(["sweep", str(task), "--seeds", "2", "--first-seed", "5", "--workers", "1",
                 "--out", str(tmp_path / "out")])
    out = capsys.readouterr().out
    assert code == 1
    assert "DISAGREES: seed 5: verdict SUCCESS but truth: seated no" in out
    assert "DISAGREES: seed 6:" in out
    folder = only_folder(tmp_path / "out")
    report = report_of(folder)
    assert report["success"] == 2 and report["verdict_agrees_with_truth"] == 0
    assert report["disagreeing_seeds"] == [5, 6]
    assert report["confusion"]["success"]["not_assembled"] == 2
    assert "- seed 5: verdict SUCCESS but truth: seated no" in (folder / "report.md").read_text()


def test_vary_a_fixed_value_reaches_the_scene(tmp_path: Path) -> None:
    """--vary z_u=3 mm: the run's sampled z_u and the simulator's true grasp error are
    3 mm; the report and the manifest say what was varied; the task file is untouched.
    (With --traces: the run's trace is kept beside its summary.)"""
    before = ESTOP_TASK.read_text()
    code = main(["sweep", str(ESTOP_TASK), "--seeds", "1", "--workers", "1", "--out",
                 str(tmp_path), "--vary", "z_u=3 mm", "--vary", "box_yaw=normal(0 deg, 1 deg)",
                 "--traces"])
    assert code in (0, 1)
    folder = only_folder(tmp_path)
    summary = summary_of(folder, 0)
    assert summary["sampled_uncertainties"]["z_u"] == 0.003
    assert abs(summary["sim_truth"]["z_u_true_m"] - 0.003) < 1e-6
    report = report_of(folder)
    assert report["varied_uncertainties"] == {"z_u": "3 mm", "box_yaw": "normal(0 deg, 1 deg)"}
    assert ESTOP_TASK.read_text() == before
    run = folder / "runs" / "0"
    assert sorted(p.name for p in run.iterdir()) == ["summary.json", "trace.csv", "trace.json"]
    assert json.loads((run / "trace.json").read_text())["seed"] == 0


@pytest.mark.parametrize(("vary", "message"), [
    ("grasp=uniform(-1 mm, 1 mm)", "declares no uncertainty 'grasp'; declared uncertainties: "
                                   "box_x, box_y, box_yaw, z_u"),
    ("z_u=uniform(-10 deg, 10 deg)", "'z_u' is a length [mm], not an angle [deg]"),
    ("z_u=uniform(10 mm, -10 mm)", "lo <= hi"),
    ("z_u=normal(0 mm, -1 mm)", "std >= 0"),
    ("z_u=triangle(0 mm, 1 mm)", "unknown distribution 'triangle'"),
    ("z_u=uniform(1 mm)", "uniform takes two quantities"),
    ("z_u=uniform(1 mm, 2 furlongs)", "--vary z_u:"),
    ("z_u", "write NAME=RANGE"),
    ("z_u=uniform(-8 mm, 8 mm", "'uniform(-8 mm, 8 mm' opens a '(' it does not close"),
    ("z_u=uniform(-8 mm, 1e400 mm)", "--vary z_u: '1e400 mm' is not a finite quantity"),
    ("z_u=fixed(1 mm, 2 mm)", "fixed takes one quantity (value), got 2"),
    ("Z_U=1 mm", "declares no uncertainty 'Z_U' (did you mean 'z_u'?)"),
])
def test_bad_vary_is_bad_input_and_makes_no_folder(vary: str, message: str, tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    """An undeclared name or an unreadable range: exit 2, a message naming the problem (and
    the declared names), nothing run, no folder made."""
    code = main(["sweep", str(ESTOP_TASK), "--seeds", "2", "--out", str(tmp_path / "out"),
                 "--vary", vary])
    err = capsys.readouterr().err
    assert code == 2
    assert message in err, err
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("extra", [["--resume", "{tmp}", "--seeds", "3"],
                                   ["--scheduler", "tcp://127.0.0.1:9", "--workers", "2"],
                                   ["--resume", "{tmp}/nothing-here"]])
def test_options_that_do_not_go_together_are_bad_input(
        extra: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--resume takes its seeds from the folder; --workers is the local pool, not a
    cluster's; a folder that is no sweep cannot be resumed: exit 2, said plainly."""
    args = [a.replace("{tmp}", str(tmp_path)) for a in extra]
    code = main(["sweep", str(ESTOP_TASK), *args])
    assert code == 2
    assert "assembly-run: error:" in capsys.readouterr().err


def test_killed_sweep_resumes_with_only_the_missing_seeds(tmp_path: Path) -> None:
    """A sweep killed (SIGKILL) mid-way keeps every finished run; --resume runs only the
    seeds without a summary, and its report covers all of them."""
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "snapfit.cli", "sweep", str(ESTOP_TASK),
                             "--seeds", "4", "--workers", "1", "--out", str(out)],
                            cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline:
            if out.exists() and list(out.glob("*/runs/*/summary.json")):
                break
            assert proc.poll() is None, "the sweep ended before it could be killed"
            time.sleep(0.05)
        os.killpg(proc.pid, signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    folder = only_folder(out)
    done_before = {int(p.parent.name) for p in folder.glob("runs/*/summary.json")}
    assert 1 <= len(done_before) < 4
    assert not (folder / "report.json").exists()
    kept = {s: summary_of(folder, s) for s in done_before}
    code = main(["sweep", "--resume", str(folder), "--workers", "1"])
    assert code == 0
    report = report_of(folder)
    assert report["runs"] == 4 and report["missing_seeds"] == []
    assert report["runs_this_invocation"] == 4 - len(done_before)
    assert [r["seed"] for r in report["rows"]] == [0, 1, 2, 3]
    for s, summary in kept.items():  # finished runs were kept, not run again
        assert summary_of(folder, s) == summary


def test_resume_refuses_a_different_task_file(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    """--resume DIR FILE with a FILE whose text is not the sweep's: exit 2, nothing run."""
    assert main(["sweep", str(lying_task(tmp_path)), "--seeds", "1", "--workers", "1",
                 "--out", str(tmp_path / "out")]) == 1
    folder = only_folder(tmp_path / "out")
    (folder / "runs" / "0" / "summary.json").unlink()
    capsys.readouterr()
    assert main(["sweep", str(ESTOP_TASK), "--resume", str(folder)]) == 2
    assert "is not the task the sweep" in capsys.readouterr().err
    assert not (folder / "runs" / "0" / "summary.json").exists()


def test_dask_cluster_gives_the_local_rows(dask_scheduler: str, tmp_path: Path,
                                           local_sweep: tuple[int, dict[str, Any], Path]
                                           ) -> None:
    """The same seeds on a real Dask cluster (scheduler + two worker processes): every
    per-seed row and summary is the local pool's, apart from the timing fields."""
    code = main(["sweep", str(ESTOP_TASK), "--seeds", "2", "--scheduler", dask_scheduler,
                 "--out", str(tmp_path)])
    assert code == 0
    folder = only_folder(tmp_path)
    report = report_of(folder)
    local = local_sweep[1]["stdout"]
    assert report["workers"] == 2 and report["backend"] == f"Dask cluster {dask_scheduler}"
    assert [untimed(r) for r in report["rows"]] == [untimed(r) for r in local["rows"]]
    local_folder = only_folder(local_sweep[2])
    for seed in (0, 1):
        assert untimed(summary_of(folder, seed)) == untimed(summary_of(local_folder, seed))


def test_ctrl_c_exits_130_keeps_finished_runs_and_says_how_to_resume(tmp_path: Path) -> None:
    """SIGINT to a sweep on two local processes: exit 130, no traceback from the workers,
    every finished run stored, and the message names the --resume command."""
    out = tmp_path / "out"
    proc = _sweep_with_a_run_stored(out, "--seeds", "6", "--workers", "2", new_session=True)
    os.killpg(proc.pid, signal.SIGINT)  # what Ctrl-C sends: the whole foreground group
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err, err
    folder = only_folder(out)
    stored = len(list(folder.glob("runs/*/summary.json")))
    assert f"assembly-run: interrupted: {stored} of 6 runs stored in {folder}" in err
    assert f"assembly-run sweep --resume {folder}" in err


def test_ctrl_c_with_traces_starts_no_seed_and_leaves_no_trace_without_its_summary(
        tmp_path: Path) -> None:
    """SIGINT as ``timeout -s INT`` sends it (to the sweep, then to its whole group) once a
    run is stored: no seed starts after it (the pool had queued seeds, which then ran to
    the end, their traces written and no summary stored), the runs in progress finish and
    are stored, so every runs/<seed>/ holding a trace has its summary.json; --resume then
    runs the rest."""
    out = tmp_path / "out"
    proc = _sweep_with_a_run_stored(out, "--seeds", "8", "--workers", "2", "--traces",
                                    new_session=True)
    stored_before = len(list(out.glob("*/runs/*/summary.json")))
    os.kill(proc.pid, signal.SIGINT)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    folder = only_folder(out)
    time.sleep(1.0)  # a worker that went on would write its traces within a run's time
    runs = {int(p.name): sorted(f.name for f in p.iterdir()) for p in folder.glob("runs/*")}
    assert all(files == ["summary.json", "trace.csv", "trace.json"] for files in runs.values()
               ), runs
    assert len(runs) <= stored_before + 2, runs  # the two in progress, no other
    assert f"assembly-run: interrupted: {len(runs)} of 8 runs stored in {folder}" in err
    assert main(["sweep", "--resume", str(folder), "--workers", "1"]) == 0
    assert [r["seed"] for r in report_of(folder)["rows"]] == list(range(8))
    assert all(sorted(f.name for f in (folder / "runs" / str(s)).iterdir())
               == ["summary.json", "trace.csv", "trace.json"] for s in range(8))


def test_sigterm_stops_a_sweep_as_ctrl_c_does(tmp_path: Path) -> None:
    """SIGTERM as ``timeout`` sends it (to the sweep, then to its group) once a run is
    stored: as Ctrl-C, no seed starts after it, the runs in progress finish and are stored
    with their traces, exit 130 with the line that says how to resume. (SIGTERM killed the
    sweep where it was: the runs whose results were on their way were lost, and their
    traces left with no summary.)"""
    out = tmp_path / "out"
    proc = _sweep_with_a_run_stored(out, "--seeds", "8", "--workers", "2", "--traces",
                                    new_session=True, why="terminated")
    os.kill(proc.pid, signal.SIGTERM)
    os.killpg(proc.pid, signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err, err
    folder = only_folder(out)
    runs = {int(p.name): sorted(f.name for f in p.iterdir()) for p in folder.glob("runs/*")}
    assert all(files == ["summary.json", "trace.csv", "trace.json"] for files in runs.values()
               ), runs
    assert f"assembly-run: interrupted: {len(runs)} of 8 runs stored in {folder}" in err


def test_a_scheduler_that_is_not_there_is_bad_input(tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    """--scheduler at an address where no scheduler listens: exit 2 within the connect
    timeout, a message naming the address, no sweep folder."""
    pytest.importorskip("distributed")
    code = main(["sweep", str(ESTOP_TASK), "--seeds", "1", "--scheduler", "tcp://127.0.0.1:9",
                 "--out", str(tmp_path / "out")])
    assert code == 2
    assert "--scheduler tcp://127.0.0.1:9: cannot reach a Dask scheduler" in \
        capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def _children(pid: int) -> list[int]:
    path = Path(f"/proc/{pid}/task/{pid}/children")
    return [int(p) for p in path.read_text().split()] if path.exists() else []


def test_a_killed_local_worker_loses_no_finished_run(tmp_path: Path) -> None:
    """SIGKILL one of the two worker processes mid-sweep: exit 1 with the --resume command,
    every finished run stored; the resume then completes the report."""
    out = tmp_path / "out"
    proc = _sweep_with_a_run_stored(out, "--seeds", "5", "--workers", "2", new_session=True,
                                    why="a worker could be killed")
    workers = _children(proc.pid)
    assert workers, "no worker processes found"
    os.kill(workers[0], signal.SIGKILL)
    _, err = proc.communicate(timeout=120)
    folder = only_folder(out)
    stored = {int(p.parent.name) for p in folder.glob("runs/*/summary.json")}
    if len(stored) == 5:  # the killed worker had nothing left to do: nothing to resume
        assert proc.returncode == 0, err
        return
    assert proc.returncode == 1, err
    assert "a worker process died" in err and f"--resume {folder}" in err
    assert main(["sweep", "--resume", str(folder), "--workers", "1"]) == 0
    report = report_of(folder)
    assert [r["seed"] for r in report["rows"]] == [0, 1, 2, 3, 4]
    assert report["runs_this_invocation"] == 5 - len(stored)


def test_a_killed_dask_worker_loses_no_run(tmp_path: Path) -> None:
    """On a cluster of two workers, one killed (with its nanny: a lost machine) after the
    first summary: Dask reruns its episode on the other worker, and every seed is stored
    with the same summary as a clean local run of that seed."""
    from tests.sweep.conftest import local_cluster

    (tmp_path / "dask").mkdir()
    with local_cluster(tmp_path / "dask") as cluster:
        out = tmp_path / "out"
        proc = _sweep_with_a_run_stored(out, "--seeds", "4", "--scheduler", cluster.address,
                                        why="a worker could be killed")
        os.killpg(cluster.workers[0].pid, signal.SIGKILL)
        _, err = proc.communicate(timeout=240)
    assert proc.returncode == 0, err
    folder = only_folder(out)
    report = report_of(folder)
    assert report["missing_seeds"] == [] and report["runs"] == 4 and report["workers"] == 2
    from snapfit.sweep.job import SweepJob, run_seed

    job = SweepJob(source=ESTOP_TASK.read_text(), file=str(ESTOP_TASK))
    assert untimed(summary_of(folder, 3)) == untimed(run_seed(job, 3))


def _hand_made_sweep(root: Path, traces: bool = False,
                     edits: dict[str, Any] | None = None) -> Path:
    """A sweep folder of ESTOP_TASK as `sweep` makes it, no run stored, with ``edits`` made
    to its sweep.json by hand (the resume must refuse them before any seed runs)."""
    from snapfit.sweep.folder import Manifest

    manifest = Manifest(task="estop_button", file=str(ESTOP_TASK),
                        source=ESTOP_TASK.read_text(encoding="utf-8"), seeds=(0, 1), vary=(),
                        traces=traces).to_json()
    manifest.update(edits or {})
    root.mkdir()
    (root / "runs").mkdir()
    (root / "sweep.json").write_text(json.dumps(manifest, indent=2))
    return root


@pytest.mark.parametrize(("key", "value", "message"), [
    ("vary", {"z_u": "uniform(1 mm)"},
     "vary.z_u: uniform takes two quantities (low, high), got 1"),
    ("vary", {"grasp": "3 mm"}, "vary.grasp: the task declares no uncertainty 'grasp'; "
                                "declared uncertainties: box_x, box_y, box_yaw, z_u"),
    ("vary", {"z_u": "3 deg"}, "vary.z_u: 'z_u' is a length [mm], not an angle [deg]"),
    ("vary", {"z_u": " "}, "vary.z_u: no range; write one as --vary takes it"),
    ("vary", {"z_u": 3}, "vary.z_u: not a text (got 3)"),
    ("vary", ["z_u"], 'vary: not an object of name: text (got ["z_u"])'),
    ("params", {"contact_force": "3 mm"}, "params.contact_force: 'contact_force' is a "
                                          "force [N], got a length [mm]"),
    # A key that is no plain word, as dsl.key_paths words it (it read "params.a b", and
    # "vary[\"it's\"]" in the vary section's own quoting).
    ("vary", {"a b": "3 mm"}, "vary['a b']: the task declares no uncertainty 'a b'; "),
    ("vary", {"it's": 3}, "vary['it\\'s']: not a text (got 3)"),
    ("params", {"a b": 3}, "params['a b']: not a text (got 3)"),
    ("params", {"a.b": "3 N"}, "params['a.b']: unknown parameter 'a.b'; "),
    ("seeds", "0", 'seeds: not a list of whole numbers (got "0")'),
    ("seeds", [0, 1, "2", 3], 'seeds[2]: not a whole number (got "2")'),  # the entry
    ("seeds", [0, True], "seeds[1]: not a whole number (got true)"),
    ("traces", "no", 'traces: not true or false (got "no")'),
    ("misclassify", 7, "misclassify: not a probability from 0 to 1 (got 7)"),
    ("version", True, "sweep manifest version true is not supported (this snapfit reads "
                      "version 1): remake it with `assembly-run sweep`"),  # True == 1 to Python
    ("format", "snapfit-trace", "not a sweep manifest (format must be 'snapfit-sweep')"),
])
def test_resume_names_the_manifest_key_of_a_hand_edit(
        key: str, value: Any, message: str, tmp_path: Path,
        capsys: pytest.CaptureFixture[str]) -> None:
    """A bad vary entry in sweep.json blamed '--vary z_u', which the resuming command did
    not give (and an undeclared one was not refused at all when every seed was stored);
    "seeds": "0" ran seed 0 and "traces": "no" kept traces. Now: exit 2 naming
    DIR/sweep.json and the key, nothing run or written."""
    folder = _hand_made_sweep(tmp_path / "sweep", edits={key: value})
    code = main(["sweep", "--resume", str(folder), "--workers", "1"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.startswith(f"assembly-run: error: {folder / 'sweep.json'}: {message}"), err
    assert "--vary z_u" not in err and "Traceback" not in err
    assert sorted(p.name for p in folder.iterdir()) == ["runs", "sweep.json"]
    assert not list((folder / "runs").iterdir())


@pytest.mark.parametrize(("params", "words"), [
    ({"contact_forse": "3 N"}, "params.contact_forse: unknown parameter 'contact_forse' (did "
                               "you mean 'contact_force'?); parameters are contact_force, "
                               "contact_gain, level_speed, push_force, lean_torque"),
    # A ':' in the value: the regex that rewrote the --param words missed it, and the
    # message named '--param contact_force=1:2 N', which the resume was not given.
    ({"contact_force": "1:2 N"}, "params.contact_force: unexpected ':' in unit ':2 N'"),
    ({"contact_force": "1e400 N"}, "params.contact_force: 1e400 N is out of range; a "
                                   "parameter value is a finite number"),
    # Not a plain word: quoted, as dsl.key_paths words a key path (it read "params.a b").
    ({"a b": "3 N"}, "params['a b']: unknown parameter 'a b'; parameters are contact_force, "
                     "contact_gain, level_speed, push_force, lean_torque"),
])
def test_resume_words_a_kept_override_at_its_key_from_the_error_fields(
        params: dict[str, str], words: str, tmp_path: Path) -> None:
    """The refusal of a hand-edited override is worded from ParamError's fields, at the
    manifest's key params.NAME, with no --param in it."""
    from snapfit.sweep.folder import SweepFolder, SweepFolderError
    from snapfit.sweep.session import _stored_task

    folder = SweepFolder.open(_hand_made_sweep(tmp_path / "sweep", edits={"params": params}))
    with pytest.raises(SweepFolderError) as e:
        _stored_task(folder)
    assert str(e.value) == (f"{folder.manifest_path}: {words} (the manifest keeps the sweep's "
                            "--param overrides: undo the edit, or start a new sweep)")


@pytest.mark.parametrize(("content", "message"), [
    (b"{", "not JSON (Expecting property name enclosed in double quotes: line 1 column 2"),
    (b"\xff{}", "not UTF-8 text (byte 0xff at 0)"),
])
def test_resume_refuses_a_manifest_that_is_no_json_in_read_json_files_words(
        content: bytes, message: str, tmp_path: Path,
        capsys: pytest.CaptureFixture[str]) -> None:
    """The manifest's refusal is dsl.json_files.read_json_file's, as every JSON file's (it
    was "cannot read the manifest (not JSON (...))", and an OS error repeated its errno and
    the path): exit 2 naming the file, nothing run or written."""
    folder = _hand_made_sweep(tmp_path / "sweep")
    (folder / "sweep.json").write_bytes(content)
    code = main(["sweep", "--resume", str(folder), "--workers", "1"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.startswith(f"assembly-run: error: {folder / 'sweep.json'}: {message}"), err
    assert "Traceback" not in err
    assert sorted(p.name for p in folder.iterdir()) == ["runs", "sweep.json"]


@pytest.mark.parametrize("damage", ["summary a folder", "summary a pipe", "run a file",
                                    "trace a folder"])
def test_resume_refuses_a_run_path_it_could_not_replace(
        damage: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """runs/1/summary.json a folder: the resume ran seed 1 and then exited 3 renaming its
    summary onto the folder (a stray temporary file left, the trace rewritten). Now: exit
    2 before any seed runs, naming the path; what was there is untouched."""
    folder = _hand_made_sweep(tmp_path / "sweep", traces=True)
    run = folder / "runs" / "1"
    if damage == "run a file":
        run.write_text("my notes")
        bad = run
    else:
        run.mkdir()
        bad = run / ("trace.csv" if damage == "trace a folder" else "summary.json")
        if damage == "summary a pipe":
            os.mkfifo(bad)
        else:
            bad.mkdir()
            (bad / "mine.txt").write_text("kept")
    before = sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))
    code = main(["sweep", "--resume", str(folder), "--workers", "1"])
    err = capsys.readouterr().err
    assert code == 2, err
    what = {"run a file": "run folder", "trace a folder": "trace"}.get(damage, "summary")
    assert err.startswith(f"assembly-run: error: {bad}: seed 1's {what} goes here, but this "
                          "is "), err
    assert "move it out of the way and resume again (seed 1 then runs again; nothing was " \
           "run or written)" in err
    assert sorted(str(p.relative_to(folder)) for p in folder.rglob("*")) == before


def test_resume_refuses_a_summary_it_cannot_read(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    """An unreadable summary may be a finished run: not run again and replaced. (Mode 000
    does not stop root, who runs CI, so the permission check is made to say no.)"""
    import snapfit.sweep.folder as folder_module

    folder = _hand_made_sweep(tmp_path / "sweep")
    summary = folder / "runs" / "1" / "summary.json"
    summary.parent.mkdir()
    summary.write_text("{}")
    real_access = os.access
    monkeypatch.setattr(folder_module.os, "access",
                        lambda p, mode: False if Path(p) == summary else real_access(p, mode))
    assert main(["sweep", "--resume", str(folder), "--workers", "1"]) == 2
    assert "cannot be read (permission denied): it may be a finished run" in \
        capsys.readouterr().err
    assert summary.read_text() == "{}"


@pytest.mark.parametrize(("edit", "token", "message"), [
    (("-> fast_z_search", "-> nowhere"), "nowhere", "unknown state 'nowhere'; states are "),
    # Found past the load (the scene's check, before any seed runs again), at its key.
    (("slot=3:", "slot=6:"), "slot=6", "slot must be a whole number from 1 to 5, got 6"),
])
def test_resume_places_a_refusal_of_the_kept_task_text_in_the_manifest(
        edit: tuple[str, str], token: str, message: str, tmp_path: Path,
        capsys: pytest.CaptureFixture[str]) -> None:
    """A hand edit of sweep.json's source was reported at the task file the text was read
    from (tasks/estop_button.task:71:126, a file with no such mistake; the scene's at its
    block, on a worker). Now: exit 2 at DIR/sweep.json, its key source and the line and
    column in the kept text, with that line; nothing run or written."""
    text = ESTOP_TASK.read_text(encoding="utf-8")
    assert text.count(edit[0]) == 1
    kept = text.replace(*edit)
    folder = _hand_made_sweep(tmp_path / "sweep", edits={"source": kept})
    code = main(["sweep", "--resume", str(folder), "--workers", "1"])
    err = capsys.readouterr().err
    assert code == 2, err
    lines = kept.splitlines()
    line = next(i for i, t in enumerate(lines) if token in t)
    col = lines[line].index(token)
    assert err.startswith(f"{folder / 'sweep.json'}: source, line {line + 1}, column "
                          f"{col + 1}: error: {message}"), err
    assert lines[line][max(col - 20, 0):col + len(token)] in err  # the line, for the caret
    assert str(ESTOP_TASK) not in err and "Traceback" not in err
    assert sorted(p.name for p in folder.iterdir()) == ["runs", "sweep.json"]
    assert not list((folder / "runs").iterdir())


def test_resume_keeps_a_damaged_runs_traces_aside_with_its_summary(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """With --traces, the damaged summary's trace.csv and trace.json were overwritten by
    the rerun. Now they are kept beside it under its number: the first that none of the
    three kept names has (trace.damaged.csv, kept by an earlier resume, takes 1), and the
    note says where; seed 0's rerun writes trace.csv and trace.json anew."""
    folder = _hand_made_sweep(tmp_path / "sweep", traces=True, edits={"seeds": [0]})
    run = folder / "runs" / "0"
    run.mkdir()
    (run / "summary.json").write_text("{my notes")
    (run / "trace.csv").write_text("the damaged run's rows")
    (run / "trace.json").write_text("the damaged run's columns")
    (run / "trace.damaged.csv").write_text("an earlier one")
    assert main(["sweep", "--resume", str(folder), "--workers", "1"]) == 0
    err = capsys.readouterr().err
    assert (f"kept as {run / 'summary.damaged-2.json'}, its run's traces as "
            f"{run / 'trace.damaged-2.csv'} and {run / 'trace.damaged-2.json'}; seed 0 runs "
            "again") in err
    assert (run / "summary.damaged-2.json").read_text() == "{my notes"
    assert (run / "trace.damaged-2.csv").read_text() == "the damaged run's rows"
    assert (run / "trace.damaged-2.json").read_text() == "the damaged run's columns"
    assert (run / "trace.damaged.csv").read_text() == "an earlier one"
    assert not (run / "summary.damaged.json").exists()
    assert summary_of(folder, 0)["seed"] == 0
    assert (run / "trace.csv").read_text().startswith("time_s,")
    assert json.loads((run / "trace.json").read_text())["format"] == "snapfit-trace"
    # Both reports listed the kept summary but not its kept traces: now beside it (a new
    # key, traces; the lone trace.damaged.csv is no kept summary's).
    [kept] = report_of(folder)["damaged_summaries_kept"]
    assert kept["file"] == "runs/0/summary.damaged-2.json"
    assert kept["traces"] == ["runs/0/trace.damaged-2.csv", "runs/0/trace.damaged-2.json"]
    md = (folder / "report.md").read_text(encoding="utf-8")
    assert ("- `runs/0/summary.damaged-2.json` (seed 0): not JSON (Expecting property name "
            "enclosed in double quotes: line 1 column 2 (char 1)); its run's traces beside "
            "it: `runs/0/trace.damaged-2.csv`, `runs/0/trace.damaged-2.json`\n") in md


def test_the_kept_traces_listed_are_those_under_their_summarys_number(
        tmp_path: Path) -> None:
    """damaged_kept pairs a kept summary with the kept trace files of its number that are
    there (summary.damaged.json has only trace.damaged.json; -2 both); a name a resume never
    gives (summary.damaged-old.json, a hand's) is listed with none."""
    from snapfit.sweep.folder import SweepFolder

    folder = _hand_made_sweep(tmp_path / "sweep", traces=True, edits={"seeds": [0]})
    run = folder / "runs" / "0"
    run.mkdir()
    for name in ("summary.damaged.json", "trace.damaged.json", "summary.damaged-2.json",
                 "trace.damaged-2.csv", "trace.damaged-2.json", "summary.damaged-old.json",
                 "trace.damaged-old.csv", "trace.damaged-3.csv"):
        (run / name).write_text("{")
    kept = SweepFolder.open(folder).damaged_kept()
    assert [(k.path.name, [t.name for t in k.traces]) for k in kept] == [
        ("summary.damaged.json", ["trace.damaged.json"]),
        ("summary.damaged-2.json", ["trace.damaged-2.csv", "trace.damaged-2.json"]),
        ("summary.damaged-old.json", [])]


def test_a_trace_that_cannot_be_kept_aside_stops_the_resume_before_any_seed_runs(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A rename that fails (here made to, for trace.json) is exit 2 naming the file, what
    was kept aside already, and that no seed ran: the rerun would overwrite it. The summary
    is moved last, so it is still there, damaged: the next resume keeps aside what is left
    (with the summary moved first, that resume saw a plain missing seed, and its rerun
    overwrote the trace.json that was left)."""
    from snapfit.sweep.folder import SweepFolder, SweepFolderError

    folder = _hand_made_sweep(tmp_path / "sweep", traces=True, edits={"seeds": [0]})
    run = folder / "runs" / "0"
    run.mkdir()
    for name in ("summary.json", "trace.csv", "trace.json"):
        (run / name).write_text("{")
    real_rename = os.rename

    def rename(src: Any, dst: Any) -> None:
        if Path(src).name == "trace.json":
            raise PermissionError(13, "Permission denied")
        real_rename(src, dst)

    monkeypatch.setattr(os, "rename", rename)
    with pytest.raises(SweepFolderError) as e:
        SweepFolder.open(folder).keep_damaged()
    assert str(e.value) == (
        f"{run / 'trace.json'}: seed 0's summary is damaged (not JSON (Expecting property "
        "name enclosed in double quotes: line 1 column 2 (char 1))), and this cannot be kept "
        "aside as trace.damaged.json (Permission denied) (trace.damaged.csv kept aside "
        "already); no seed was run")
    assert (run / "trace.json").read_text() == "{" and (run / "summary.json").exists()
    monkeypatch.setattr(os, "rename", real_rename)  # the next resume can rename
    kept = SweepFolder.open(folder).keep_damaged()
    assert [(k.path.name, [t.name for t in k.traces]) for k in kept] == [
        ("summary.damaged-2.json", ["trace.damaged-2.json"])]
    assert (run / "trace.damaged.csv").read_text() == "{"


def test_resume_keeps_a_damaged_summary_aside_and_runs_its_seed_again(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A damaged runs/0/summary.json (not JSON) was replaced by the rerun, and lost. Now it
    is renamed to summary.damaged-2.json (summary.damaged.json, kept by an earlier resume,
    is not overwritten), the resume says so on stderr and both reports list every kept
    one; seed 0 runs again into summary.json."""
    folder = _hand_made_sweep(tmp_path / "sweep", edits={"seeds": [0]})
    run = folder / "runs" / "0"
    run.mkdir()
    (run / "summary.json").write_text("{my notes")
    (run / "summary.damaged.json").write_text("[]")
    assert main(["sweep", "--resume", str(folder), "--workers", "1"]) == 0
    err = capsys.readouterr().err
    assert (f"note: {run / 'summary.json'} was damaged (not JSON (") in err
    assert f"kept as {run / 'summary.damaged-2.json'}; seed 0 runs again" in err
    assert (run / "summary.damaged-2.json").read_text() == "{my notes"
    assert (run / "summary.damaged.json").read_text() == "[]"
    assert summary_of(folder, 0)["seed"] == 0
    report = report_of(folder)
    assert report["runs"] == 1 and report["missing_seeds"] == []
    assert [(k["file"], k["problem"][:8], k["traces"])
            for k in report["damaged_summaries_kept"]] == [
        ("runs/0/summary.damaged.json", "not a ru", []),
        ("runs/0/summary.damaged-2.json", "not JSON", [])]
    md = (folder / "report.md").read_text(encoding="utf-8")
    assert "- `runs/0/summary.damaged-2.json` (seed 0): not JSON (" in md
    assert "traces beside it" not in md  # a sweep without --traces kept none


def test_a_sweep_of_a_relative_task_file_resumes_from_another_folder_and_copied(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """sweep.json kept the task file as typed (tasks/estop_button.task) and nothing else,
    so a resume run elsewhere looked for its snap model (models/snap.json, beside the task)
    in the wrong folder and blamed the kept text. It keeps the folder it was typed in too:
    a resume from another folder reads the text as from there, and a sweep folder copied to
    another checkout (where that folder is not) resumes from the checkout's root."""
    out = tmp_path / "out"
    monkeypatch.chdir(ROOT)
    typed = str(ESTOP_TASK.relative_to(ROOT))
    assert main(["sweep", typed, "--seeds", "1", "--workers", "1", "--out", str(out)]) == 0
    folder = only_folder(out)
    manifest = json.loads((folder / "sweep.json").read_text())
    assert (manifest["file"], manifest["cwd"]) == (typed, str(ROOT))
    summary = folder / "runs" / "0" / "summary.json"
    kept = summary.read_text()
    summary.unlink()
    monkeypatch.chdir(tmp_path)
    assert main(["sweep", "--resume", str(folder), "--workers", "1"]) == 0
    assert report_of(folder)["runs"] == 1
    assert json.loads(summary.read_text())["cycle_time_s"] == json.loads(kept)["cycle_time_s"]
    # Copied: the folder it was typed in is not on this machine; from the checkout's root.
    manifest["cwd"] = str(tmp_path / "elsewhere" / "checkout")
    (folder / "sweep.json").write_text(json.dumps(manifest))
    summary.unlink()
    monkeypatch.chdir(ROOT)
    assert main(["sweep", "--resume", str(folder), "--workers", "1"]) == 0


def test_a_summary_link_to_nothing_is_kept_aside_not_replaced(tmp_path: Path) -> None:
    """A runs/<seed>/summary.json that is a link to a file not there was replaced by the
    rerun without a word: it is kept aside as a damaged one is (the link, named)."""
    from snapfit.sweep.folder import SweepFolder

    folder = _hand_made_sweep(tmp_path / "sweep", edits={"seeds": [0]})
    run = folder / "runs" / "0"
    run.mkdir()
    (run / "summary.json").symlink_to(tmp_path / "gone.json")
    [kept] = SweepFolder.open(folder).keep_damaged()
    assert kept.path == run / "summary.damaged.json" and kept.path.is_symlink()
    assert kept.problem == f"a link to {tmp_path / 'gone.json'}, which is not there"
    assert not os.path.lexists(run / "summary.json")


def test_vary_takes_the_task_syntaxs_fixed_as_the_bare_value() -> None:
    """sweeps.md says RANGE is written as in a .task file, whose fixed value is
    fixed(3 mm): it was refused as an unknown distribution."""
    from snapfit.sweep.vary import parse_range

    assert parse_range("fixed(3 mm)", "--vary z_u") == parse_range("3 mm", "--vary z_u")
    assert parse_range(" fixed( -2 deg ) ", "--vary box_yaw").params_si == (
        parse_range("-2 deg", "--vary box_yaw").params_si)


def test_a_ctrl_c_after_every_run_is_stored_still_writes_the_report(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    """A Ctrl-C that took effect after the last run was stored exited 130 with 'N of N runs
    stored' and no report (a --resume wrote it, with no throughput): the sweep is whole,
    so its report is written, with a note, and it exits as a finished sweep."""
    from snapfit.sweep.pool import LocalPool

    results = LocalPool.results

    def then_interrupted(self: LocalPool, *args: Any, **kw: Any) -> Any:
        yield from results(self, *args, **kw)
        raise KeyboardInterrupt

    monkeypatch.setattr(LocalPool, "results", then_interrupted)
    code = main(["sweep", str(ESTOP_TASK), "--seeds", "1", "--workers", "1", "--out",
                 str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 0, err
    folder = only_folder(tmp_path)
    assert f"note: stopped after every run was stored: the sweep is whole and its report is " \
           f"written in {folder}" in err
    assert report_of(folder)["runs"] == 1 and report_of(folder)["episodes_per_min"] > 0
