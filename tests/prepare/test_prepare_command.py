"""assembly-run prepare end to end: a small run (two rounds, one trial per pair), the file
format, the recorded initial states against the truth, and bad input.

The initial states are checked by an independent path: each sampled row's trial is run
again from its seed, paused on entering the element (``RunOptions.stop_at``), and the
runner's own truth summary read there.
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import Any

import pytest

import dsl.json_files
from learn.errors import ModelError
from learn.peg_dataset import HEADER_KEYS
from learn.peg_dataset import read_dataset as learned_dataset
from runtime.run_options import RunOptions
from snapfit.cli import main
from snapfit.prepare.dataset import (
    ROW_KEYS,
    VERSION,
    DatasetError,
    read_dataset,
    write_dataset,
)
from snapfit.prepare.recipes import TRIAL_STATE
from snapfit.prepare.session import header_text
from snapfit.prepare.trial import TrialJob
from snapfit.runner import compile_for_scene, run_episode
from tests.no_hang import within
from tests.paths import ROOT
from tests.prepare.test_elements import PEG_TASK


@pytest.fixture(scope="module")
def small_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[int, Path, str]:
    out = tmp_path_factory.mktemp("prepare")
    code = main(["prepare", str(PEG_TASK), "--per-pair", "1", "--concept", "3", "--rounds",
                 "2", "--workers", "1", "--out", str(out)])
    folders = list(out.iterdir())
    assert len(folders) == 1
    return code, folders[0], (folders[0] / "report.md").read_text(encoding="utf-8")


def test_writes_the_dataset_and_the_report(small_run: tuple[int, Path, str]) -> None:
    code, folder, report = small_run
    assert code == 0
    assert {p.name for p in folder.iterdir()} == {"dataset.jsonl", "report.md", "report.json"}
    assert "## Transitions (initial state x element -> next states, trials)" in report
    figures = json.loads((folder / "report.json").read_text(encoding="utf-8"))
    assert figures["rounds"][0] == ["S0"] and len(figures["rounds"]) == 2
    assert figures["wall_s"] > 0


def test_the_file_format(small_run: tuple[int, Path, str]) -> None:
    _, folder, _ = small_run
    lines = (folder / "dataset.jsonl").read_text(encoding="utf-8").splitlines()
    head = json.loads(lines[0])
    assert (head["format"], head["version"]) == ("snapfit.peg_dataset", 1)
    assert set(HEADER_KEYS) <= set(head)
    assert head["elements"] == ["Left", "Right", "Downward", "CW", "CCW"]
    assert head["channels"] == ["Fy", "Fz", "Mtheta", "y", "z", "theta"]
    assert head["sample_period_s"] == pytest.approx(0.005)
    concept = head["initial_concept"]
    assert concept["trials"] == 3 and sum(concept["next_states"].values()) == 3
    rows = [json.loads(line) for line in lines[1:]]
    # round 1: S0 x 5 elements (Downward 3 times); round 2: the states those reached
    s0 = [r for r in rows if r["intended_state"] == "S0"]
    assert len(s0) == 7
    assert len(rows) == 7 + 5 * len(head["prepared_states"][1:])
    for r in rows:
        assert set(ROW_KEYS) <= set(r)
        assert r["element"] in head["elements"]
        assert r["end_reason"] in ("step", "Fz", "Fy", "Mtheta", "timeout") \
            or r["end_reason"].startswith("abort:")
        n = len(r["series"]["Fz"])
        # (Downward from a surface ends within a few samples: it is pressed at once)
        assert n >= 1 and all(len(r["series"][c]) == n for c in head["channels"])
        # one sample per 5 ms over the element's visit
        assert n == pytest.approx(r["duration_s"] / 0.005, abs=2)
        assert all(isinstance(v, float | int) for v in r["series"]["Fy"])
    # Downward from S0 ends on a surface (Fz) or in the slot (its step); the peg felt it
    downs = [r for r in s0 if r["element"] == "Downward"]
    assert all(r["end_reason"] in ("Fz", "step") for r in downs)
    assert any(max(r["series"]["Fz"]) > 10.0 for r in downs if r["end_reason"] == "Fz")
    assert read_dataset(folder / "dataset.jsonl")[1] == rows


def _truth_on_entering(row: dict[str, Any]) -> str:
    _, header = header_text(PEG_TASK)
    task = TrialJob(header, str(PEG_TASK), ()).task(row["intended_state"], row["element"])
    report = run_episode(compile_for_scene(task), row["seed"], RunOptions(stop_at=TRIAL_STATE))
    return str(report.sim_truth["contact_state"])


def test_initial_states_are_the_truths(small_run: tuple[int, Path, str]) -> None:
    _, folder, _ = small_run
    _, rows = read_dataset(folder / "dataset.jsonl")
    picked = [rows[0], *rows[7::9]]  # one of S0, then every ninth of round 2
    for row in picked:
        assert _truth_on_entering(row) == row["initial_state"], row["seed"]


def test_read_dataset_refuses_other_files(tmp_path: Path) -> None:
    """The header is checked in learn observation's words (learn.peg_dataset.header_problem),
    the line named."""
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"format": "other"}\n', encoding="utf-8")
    with pytest.raises(DatasetError, match=re.escape(
            "bad.jsonl:1: not a peg dataset (format must be 'snapfit.peg_dataset')")):
        read_dataset(bad)
    header = {"task": "t", "elements": ["Left"], "channels": ["Fy"], "sample_period_s": 0.005}
    row = {"element": "Left", "seed": 1, "intended_state": "S1", "initial_state": "S1",
           "next_state": "S1", "end_reason": "step", "duration_s": 1.0,
           "series": {"Fz": [0.0]}}
    path = write_dataset(tmp_path / "d.jsonl", header, [row])
    with pytest.raises(DatasetError, match=r"d.jsonl:2: the series are \['Fz'\]"):
        read_dataset(path)
    row["series"] = {"Fy": [0.0]}
    write_dataset(path, {**header, "version": VERSION + 1}, [row])
    with pytest.raises(DatasetError, match=re.escape(
            "d.jsonl:1: peg dataset version 2 is not supported (this snapfit reads version 1): "
            "remake it with `assembly-run prepare`")):
        read_dataset(path)
    path.unlink()
    write_dataset(path, {**header, "version": True}, [row])  # True == 1 to Python
    with pytest.raises(DatasetError, match=re.escape("peg dataset version true is not")):
        read_dataset(path)


@pytest.mark.parametrize(("edit", "says"), [
    ({"format": "other"}, "not a peg dataset (format must be 'snapfit.peg_dataset')"),
    ({"version": True}, "peg dataset version true is not supported (this snapfit reads "
                        "version 1): remake it with `assembly-run prepare`"),
    ({"task": None}, "the header lacks task"),
])
def test_both_dataset_readers_refuse_a_header_in_the_same_words(
        tmp_path: Path, edit: dict[str, Any], says: str) -> None:
    """prepare's reader and learn observation's each had their own check of the header
    (and its words: "version True" here, "version True;" there); they share one."""
    header = {"task": "t", "elements": ["Left"], "channels": ["Fy"], "sample_period_s": 0.005}
    row = {"element": "Left", "seed": 1, "intended_state": "S1", "initial_state": "S1",
           "next_state": "S1", "end_reason": "step", "duration_s": 1.0,
           "series": {"Fy": [0.0]}}
    path = tmp_path / "d.jsonl"
    write_dataset(path, header, [row])
    head = {k: v for k, v in {**json.loads(path.read_text().splitlines()[0]), **edit}.items()
            if v is not None}
    path.write_text(json.dumps(head) + "\n" + path.read_text().splitlines()[1] + "\n")
    with pytest.raises(DatasetError) as prepared:
        read_dataset(path)
    with pytest.raises(ModelError) as learned:
        learned_dataset(path)
    assert str(prepared.value) == f"{path}:1: {says}"
    assert (learned.value.path, learned.value.reason) == (f"{path}:1", says)


def _dataset_file(tmp_path: Path, kind: str, monkeypatch: pytest.MonkeyPatch) -> tuple[Path, str]:
    """A dataset path of ``kind`` and the place (FILE or FILE:LINE) a refusal names."""
    header = {"task": "t", "elements": ["Left"], "channels": ["Fy"], "sample_period_s": 0.005}
    row = {"element": "Left", "seed": 1, "intended_state": "S1", "initial_state": "S1",
           "next_state": "S1", "end_reason": "step", "duration_s": 1.0,
           "series": {"Fy": [0.0]}}
    path = write_dataset(tmp_path / "d.jsonl", header, [row, row])
    if kind == "a pipe":
        path.unlink()
        os.mkfifo(path)
    elif kind == "too large":
        monkeypatch.setattr(dsl.json_files, "MAX_JSON_BYTES", path.stat().st_size - 1)
    elif kind in ("a bad line", "not UTF-8", "a list"):
        lines = path.read_bytes().split(b"\n")
        lines.insert(1, b"")  # a blank line is counted: the bad one is line 4
        lines[3] = {"a bad line": lines[3][:-1], "not UTF-8": b"\xff" + lines[3],
                    "a list": b"[1, 2]"}[kind]
        path.write_bytes(b"\n".join(lines))
        return path, f"{path}:4"
    return path, str(path)


@pytest.mark.parametrize(("kind", "says"), [
    ("a pipe", "not a regular file (a pipe or a device is never read)"),
    ("too large", "{size:,} bytes, more than the {limit:,} a JSON file may have"),
    ("a bad line", "not JSON (Expecting ',' delimiter, column "),
    ("not UTF-8", "not UTF-8 text (byte 0xff at 0)"),
    ("a list", "a line must be a JSON object (a trial)"),
])
def test_both_dataset_readers_refuse_a_file_as_every_json_file_is_refused(
        tmp_path: Path, kind: str, says: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """prepare's reader neither refused a pipe (its read blocked for ever) nor a file too
    large, and said "not JSON lines (...)" of a bad line without its number; both readers
    now read the file through learn.peg_dataset.read_lines, whose file checks are
    dsl.json_files.read_json_file's, and name the line at fault."""
    path, where = _dataset_file(tmp_path, kind, monkeypatch)
    if kind == "too large":
        says = says.format(size=path.stat().st_size, limit=dsl.json_files.MAX_JSON_BYTES)
    with within(10), pytest.raises(DatasetError) as prepared:
        read_dataset(path)
    with within(10), pytest.raises(ModelError) as learned:
        learned_dataset(path)
    assert str(prepared.value).startswith(f"{where}: {says}"), prepared.value
    assert learned.value.path == where and learned.value.reason.startswith(says)
    assert str(prepared.value) == str(learned.value)


@pytest.mark.parametrize(("args", "message"), [
    (["--per-pair", "0"], "--per-pair is a whole number >= 1"),
    (["--per-pair", "2", "--sample-period", "2.5"],
     "not a whole number, from 1 to 10,000, of the robot's control periods"),
    (["--per-pair", "2", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"],
     "drop --workers"),
])
def test_bad_options_exit_2(args: list[str], message: str, tmp_path: Path,
                            capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["prepare", str(PEG_TASK), *args, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())


def test_a_task_of_another_scene_exits_2(tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    estop = ROOT / "tasks" / "estop_button.task"
    assert main(["prepare", str(estop), "--per-pair", "1", "--out", str(tmp_path)]) == 2
    assert "this task's scene is 'estop_box'" in capsys.readouterr().err
