"""The folder sweeps are made in, given where a sweep folder is wanted: its sweeps named.

``--resume``, ``compare`` and ``learn ... --from`` said "not a sweep folder (no runs/)" or
"no sweep.json there" of the ``--out`` parent, which does not say what to give.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from snapfit.cli import main

COMMANDS = [
    ["sweep", "--resume", "{dir}"],
    ["compare", "{dir}", "{dir}"],
    ["learn", "snap", "--from", "{dir}", "--out", "{tmp}/m.json"],
    ["learn", "approach", "--from", "{dir}", "--out", "{tmp}/a.json"],
]


def _sweeps(parent: Path, names: list[str]) -> list[Path]:
    """Folders that look like sweeps in ``parent``, made in the order of ``names`` (the
    last the newest), each with its manifest and runs/."""
    made = []
    for i, name in enumerate(names):
        folder = parent / name
        (folder / "runs").mkdir(parents=True)
        (folder / "sweep.json").write_text("{}\n", encoding="utf-8")
        os.utime(folder / "sweep.json", (1_000_000 + i, 1_000_000 + i))
        made.append(folder)
    return made


def _run(args: list[str], folder: Path, tmp_path: Path,
         capsys: pytest.CaptureFixture[str]) -> str:
    code = main([a.replace("{dir}", str(folder)).replace("{tmp}", str(tmp_path))
                 for a in args])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err
    return err


@pytest.mark.parametrize("args", COMMANDS, ids=lambda a: " ".join(a[:2]))
def test_the_out_parent_names_its_newest_sweeps(
        args: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    parent = tmp_path / "sweeps"
    _, b, c, d = _sweeps(parent, ["t-sweep-1", "t-sweep-2", "peg-sweep-3", "t-sweep-4"])
    err = _run(args, parent, tmp_path, capsys)
    given = "--from " if "--from" in args else "--resume " if "--resume" in args else ""
    assert (f"{given}{parent}: not a sweep folder, but the folder 4 sweeps were made in "
            f"(sweep --out); did you mean one of them? the newest: {d}, {c}, {b} (and 1 "
            "older)") in err, err
    assert not list(tmp_path.glob("*.json"))


def test_one_sweep_inside_is_named_as_what_was_meant(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    parent = tmp_path / "sweeps"
    (only,) = _sweeps(parent, ["t-sweep-1"])
    err = _run(["compare", str(parent), str(only)], parent, tmp_path, capsys)
    assert (f"{parent}: not a sweep folder, but the folder a sweep was made in (sweep --out); "
            f"did you mean {only}?") in err, err


@pytest.mark.parametrize("case", ["empty", "missing", "file"])
def test_a_folder_that_is_no_sweep_is_refused_in_one_wording_by_the_four_commands(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], case: str) -> None:
    """An empty folder, a path that is not there and a file were refused in four wordings
    (resume: 'sweep.json: no such file', compare and learn snap: 'no runs/', learn
    approach: 'no such sweep folder', even for a file that exists): now in one."""
    given = tmp_path / case
    if case == "empty":
        (given / "other").mkdir(parents=True)
    elif case == "file":
        given.write_text("not a sweep\n")
    said = {"empty": "not a sweep folder: it holds neither sweep.json nor runs/",
            "missing": "no such folder", "file": "a file, not a sweep folder"}[case]
    for argv, name in ((["compare", str(given), str(given)], str(given)),
                       (["sweep", "--resume", str(given)], f"--resume {given}"),
                       (["learn", "snap", "--from", str(given), "--out",
                         str(tmp_path / "m.json")], f"--from {given}"),
                       (["learn", "approach", "--from", str(given), "--out",
                         str(tmp_path / "a.json")], f"--from {given}")):
        err = _run(argv, tmp_path, tmp_path, capsys)
        assert f"{name}: {said} (a folder `assembly-run sweep` made holds its sweep.json " \
               "and runs/)" in err, (argv, err)


def test_a_folder_with_runs_but_no_manifest_is_not_listed_as_a_sweep(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A checkout's root, with the runs/ that `run` makes there, is not named among the
    sweeps of the folder that holds it: only a folder with a sweep.json is."""
    parent = tmp_path / "work"
    (parent / "checkout" / "runs" / "estop_button-seed0-1").mkdir(parents=True)
    (sweep,) = _sweeps(parent, ["t-sweep-1"])
    err = _run(["sweep", "--resume", str(parent)], parent, tmp_path, capsys)
    assert f"did you mean {sweep}?" in err and "checkout" not in err, err
