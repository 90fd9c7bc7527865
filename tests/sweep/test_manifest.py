"""learn.sweep_manifest: a sweep folder's sweep.json has one reader, which `sweep --resume`
(snapfit.sweep.folder.SweepFolder.open) and `learn approach` (learn.approach_data.
sweep_task) both read it with: each refusal of the file is the same words from both,
and what they take from it (the task text, where it was read from, where a refusal of it
is placed) is the same. They had a reader each: learn approach took a file of another
format and a manifest without its seeds, and worded every defect its own way."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import pytest

import dsl.json_files
from learn.approach_data import sweep_task
from learn.errors import ApproachDataError, SweepManifestError
from learn.sweep_manifest import MANIFEST, Manifest, read_manifest
from snapfit.cli import main
from snapfit.sweep.folder import SweepFolder, SweepFolderError
from tests.no_hang import within
from tests.sweep.helpers import ESTOP_TASK

AGAIN = "the manifest is the sweep's own record: undo the edit, or start a new sweep"
# Which of the two is wrong, as every versioned file says it (dsl.versioned): both were "not
# a snapfit-sweep manifest of version 1".
NOT_THIS_FORMAT = "not a sweep manifest (format must be 'snapfit-sweep')"
NOT_THIS_VERSION = ("sweep manifest version {} is not supported (this snapfit reads version "
                    "1): remake it with `assembly-run sweep`")


def _manifest() -> Manifest:
    return Manifest(task="estop_button", file=str(ESTOP_TASK),
                    source=ESTOP_TASK.read_text(encoding="utf-8"), seeds=(0, 1),
                    vary=(("z_u", "uniform(-1 mm, 1 mm)"),), traces=False,
                    params=(("contact_force", "4 N"),), cwd=str(ESTOP_TASK.parents[1]))


def _sweep(tmp_path: Path, damage: str | dict[str, Any] | None = None) -> Path:
    """A sweep folder as `sweep` makes it, its sweep.json then damaged: by a dict of key
    edits (None drops the key), or made one of the kinds named."""
    root = SweepFolder.create(tmp_path, _manifest()).root
    path = root / MANIFEST
    if isinstance(damage, dict):
        data = {**json.loads(path.read_text()), **damage}
        path.write_text(json.dumps({k: v for k, v in data.items() if v is not None}))
    elif damage == "missing":
        path.unlink()
    elif damage == "a folder":
        path.unlink()
        path.mkdir()
    elif damage == "a pipe":
        path.unlink()
        os.mkfifo(path)
    elif damage is not None:
        path.write_text(damage)
    return root


@pytest.mark.parametrize(("damage", "says"), [
    ("missing", "no such file, so not a sweep folder: give a folder that 'assembly-run "
                "sweep' made"),
    ("a folder", "a folder, not a sweep manifest"),
    ("a pipe", "not a regular file (a pipe or a device is never read)"),
    ("{", "not JSON (Expecting property name enclosed in double quotes: line 1 column 2 "
          "(char 1))"),
    ("[1]", NOT_THIS_FORMAT),
    ({"format": "snapfit-trace"}, NOT_THIS_FORMAT),
    ({"version": 2}, NOT_THIS_VERSION.format(2)),
    ({"version": True}, NOT_THIS_VERSION.format("true")),  # True == 1 to Python
    ({"version": None}, NOT_THIS_VERSION.format("null")),
    ({"seeds": None}, "no key 'seeds' (a sweep's manifest has it); give a folder that "
                      "'assembly-run sweep' made"),
    ({"source": None}, "no key 'source' (a sweep's manifest has it); give a folder that "
                       "'assembly-run sweep' made"),
    ({"file": 3}, f"file: not a text (got 3); {AGAIN}"),
    ({"cwd": []}, f"cwd: not a text (got []); {AGAIN}"),
    ({"seeds": "0"}, f'seeds: not a list of whole numbers (got "0"); {AGAIN}'),
])
def test_resume_and_learn_approach_refuse_a_manifest_in_the_same_words(
        tmp_path: Path, damage: str | dict[str, Any], says: str) -> None:
    root = _sweep(tmp_path, damage)
    path = root / MANIFEST
    with within(10), pytest.raises(SweepManifestError) as read:
        read_manifest(root)
    with within(10), pytest.raises(SweepFolderError) as resumed:
        SweepFolder.open(root)
    with within(10), pytest.raises(ApproachDataError) as learned:
        sweep_task(root)
    assert (read.value.path, read.value.reason) == (str(path), says)
    assert (learned.value.path, learned.value.reason) == (str(path), says)
    assert str(resumed.value) == str(learned.value) == f"{path}: {says}"


def test_a_manifest_too_large_is_refused_by_both(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    root = _sweep(tmp_path)
    size = (root / MANIFEST).stat().st_size
    monkeypatch.setattr(dsl.json_files, "MAX_JSON_BYTES", size - 1)
    says = f"{root / MANIFEST}: {size:,} bytes, more than the {size - 1:,} a JSON file may have"
    with pytest.raises(SweepFolderError) as resumed:
        SweepFolder.open(root)
    with pytest.raises(ApproachDataError) as learned:
        sweep_task(root)
    assert str(resumed.value) == str(learned.value) == says


def test_both_take_the_same_task_text_from_it(tmp_path: Path) -> None:
    """What `sweep` wrote is read back whole, and learn approach's task text is the
    resume's: the same text, read as from the same file (the folder it was typed in), its
    refusals placed at sweep.json's key source."""
    root = _sweep(tmp_path)
    folder = SweepFolder.open(root)
    assert folder.manifest == read_manifest(root) == _manifest()
    assert sweep_task(root).text == folder.task_text
    assert (folder.task_text.host, folder.task_text.key) == (str(root / MANIFEST), "source")


@pytest.mark.parametrize("damage", ["a pipe", {"traces": "no"}])
def test_both_commands_exit_2_with_the_same_message(
        tmp_path: Path, damage: str | dict[str, Any],
        capsys: pytest.CaptureFixture[str]) -> None:
    """`sweep --resume` and `learn approach --from` on one damaged folder: exit 2, the same
    line (a pipe refused before it is opened: neither hangs), nothing written."""
    root = _sweep(tmp_path / "s", damage)
    with within(30):
        resumed = main(["sweep", "--resume", str(root), "--workers", "1"])
        resumed_err = capsys.readouterr().err
        learned = main(["learn", "approach", "--from", str(root), "--out",
                        str(tmp_path / "a.json")])
        learned_err = capsys.readouterr().err
    assert resumed == learned == 2
    assert resumed_err == learned_err, (resumed_err, learned_err)
    assert resumed_err.startswith(f"assembly-run: error: {root / MANIFEST}: ")
    assert "Traceback" not in resumed_err
    assert not (tmp_path / "a.json").exists() and not list((root / "runs").iterdir())


def test_the_resume_command_a_message_gives_pastes_as_one_argument() -> None:
    """A sweep folder whose path has a blank (or a quote) is quoted, so the command the
    interrupted sweep, learn snap and learn approach print can be pasted as it is."""
    import shlex

    from learn.sweep_manifest import resume_command

    assert resume_command("sweeps/a-sweep") == "assembly-run sweep --resume sweeps/a-sweep"
    for folder in ("my sweeps/a-sweep", "it's/a-sweep"):
        assert shlex.split(resume_command(folder))[-1] == folder
