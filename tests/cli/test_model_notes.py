"""``check``, ``explain`` and ``run`` note a snap model learned on another task.

A snap model records the task its sweep ran (``provenance.task``, ``task_file``,
``task_sha256``: learn/provenance.py). Naming one learned on another task, or on another
text of this task, is no fault (a faster design of a task may use its snap model), so it is
a note at the model's path, which ``check --strict`` does not count; another text that
reads as the same task (the twin in the other syntax), the shipped model (learned on
the shipped task) and a model that records no task (an older one) get none.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from learn.provenance import text_sha256
from snapfit.cli import main
from tests.paths import TASK_MODELS, TASKS

NOTE = "note: snap model 'models/snap.json' was learned on "


TASK_KEYS = ("task", "task_file", "task_sha256", "task_model_sha256")


def _folder(tmp_path: Path, **provenance: str) -> Path:
    """``tmp_path`` with the shipped e-stop task in both syntaxes and ``models/snap.json``:
    the shipped model without the task it records (as an older model, which records
    none), then ``provenance`` given."""
    (tmp_path / "models").mkdir(parents=True)
    model = json.loads((TASK_MODELS / "snap.json").read_text(encoding="utf-8"))
    for key in TASK_KEYS:
        model["provenance"].pop(key, None)
    model["provenance"].update(provenance)
    (tmp_path / "models" / "snap.json").write_text(json.dumps(model), encoding="utf-8")
    for name in ("estop_button.task", "estop_button.yaml"):
        shutil.copy(TASKS / name, tmp_path / name)
    return tmp_path


def _check(path: Path, capsys: pytest.CaptureFixture[str]) -> tuple[str, str]:
    assert main(["check", "--strict", str(path)]) == 0  # a note is no warning
    out = capsys.readouterr()
    return out.out, out.err


def test_a_model_of_another_task_is_noted_at_its_path(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Learned on 'estop_other': check names the model, that task and this one, at the
    quoted path, and counts the note in its summary; --strict still passes."""
    folder = _folder(tmp_path, task="estop_other", task_file="cell/estop_other.task",
                     task_sha256="0" * 64)
    task = folder / "estop_button.task"
    out, err = _check(task, capsys)
    assert err.startswith(f"{task}:213:22: {NOTE}the task 'estop_other' "
                          "(cell/estop_other.task), another task than 'estop_button': it holds "
                          "here if this task's snaps look like that task's "
                          "[states.push.until[0]]\n")
    assert "hint: measure it on this task's runs: `assembly-run learn snap --evaluate " in err
    assert out.rstrip().endswith("0 warnings, 1 note")


def test_another_text_of_the_task_is_noted_unless_it_reads_as_the_same(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Learned on the .task file's text: the .yaml twin reads as the same task (no note);
    once the .task file is edited, the model's text is no file's, and both get a note."""
    first = _folder(tmp_path / "a")
    text = (first / "estop_button.task").read_text(encoding="utf-8")
    folder = _folder(tmp_path / "b", task="estop_button",
                     task_file=str(first / "estop_button.task"),
                     task_sha256=text_sha256(text))
    for name in ("estop_button.task", "estop_button.yaml"):  # the very text; its twin
        out, err = _check(folder / name, capsys)
        assert "note" not in err and out.rstrip().endswith("0 warnings"), name
    (first / "estop_button.task").write_text(text + "# edited\n", encoding="utf-8")
    _, err = _check(folder / "estop_button.yaml", capsys)
    assert (f"{NOTE}another text of this task (the task 'estop_button' "
            f"({first / 'estop_button.task'}), sha256 {text_sha256(text)[:12]}, this file's "
            in err)
    assert "an edit since, or the task in the other syntax; it holds if the snaps are " \
           "unchanged" in err


def test_a_model_that_records_no_task_gets_no_note(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """An older model records no task: nothing to compare, nothing said; explain says
    its task is not recorded."""
    task = _folder(tmp_path) / "estop_button.task"
    out, err = _check(task, capsys)
    assert "note" not in err and "note" not in out
    assert main(["explain", str(task)]) == 0
    out = capsys.readouterr().out
    assert "fitted on 40 snaps (of a task it does not record: an older model)" in out
    assert "notes:" not in out


def test_the_shipped_model_records_the_shipped_task_and_notes_nothing_there(
        capsys: pytest.CaptureFixture[str]) -> None:
    """The shipped model was learned on the shipped e-stop task (docs/learning.md's
    commands): that task and its YAML twin read as the task it records, so no note; the
    task model's digest says so in any checkout, wherever the file was learned."""
    model = json.loads((TASK_MODELS / "snap.json").read_text(encoding="utf-8"))
    assert model["provenance"]["task"] == "estop_button"
    for name in ("estop_button.task", "estop_button.yaml"):
        out, err = _check(TASKS / name, capsys)
        assert "note" not in err and out.rstrip().endswith("0 warnings"), name
    assert main(["explain", str(TASKS / "estop_button.task")]) == 0
    assert "fitted on 40 snaps of the task 'estop_button' (" in capsys.readouterr().out


def test_explain_and_run_say_it_too(tmp_path: Path,
                                    capsys: pytest.CaptureFixture[str]) -> None:
    """explain lists the note after the warnings and names the model's task beside its
    window; run prints it before it starts (paused at the first search: a short run)."""
    folder = _folder(tmp_path, task="estop_other", task_sha256="0" * 64)
    task = folder / "estop_button.task"
    assert main(["explain", str(task)]) == 0
    out = capsys.readouterr().out
    assert "fitted on 40 snaps of the task 'estop_other'\n" in out
    assert f"notes: 1\n  {task}:213:22: {NOTE}the task 'estop_other', another task " in out
    assert main(["run", str(task), "--until", "fast_z_search",
                 "--out", str(tmp_path / "runs")]) == 0
    assert f"{task}:213:22: {NOTE}the task 'estop_other', another" in capsys.readouterr().err


APPROACH_NOTE = "note: approach model 'models/approach.json' was learned on "


def test_the_shipped_fast_task_notes_the_twin_its_profiles_were_learned_on(
        capsys: pytest.CaptureFixture[str]) -> None:
    """The fast task's profiles were learned on its twin without them (docs/approach.md),
    on purpose: one note for the model (named by three searches), at its first path, in
    words that hold for that case; and one for the snap model, learned on the plain task
    (measured on the fast task's runs in docs/learning.md); check --strict passes."""
    out, err = _check(TASKS / "estop_button_fast.task", capsys)
    assert err.count("note:") == 2
    assert (f"{TASKS / 'estop_button_fast.task'}:172:22: {NOTE}the task 'estop_button' "
            in err)
    assert (f"{TASKS / 'estop_button_fast.task'}:57:32: {APPROACH_NOTE}the task "
        "'estop_button_fast_plain' (/tmp/estop_plain/estop_button_fast_plain.task), another "
        "task than 'estop_button_fast': its contact positions hold if that task's searches "
        "are the same as this one's (slow_z_search, y_search, drop) "
        "[states.slow_z_search.constraints.z.profile]\n") in err
    assert out.rstrip().endswith("0 warnings, 2 notes")


def _fast(tmp_path: Path, **record: str | None) -> Path:
    """The fast task in ``tmp_path`` with the shipped models, the approach model's ``task``,
    ``task_file`` and ``task_sha256`` set to ``record`` (None: the key removed)."""
    (tmp_path / "models").mkdir(parents=True)
    shutil.copy(TASK_MODELS / "snap.json", tmp_path / "models" / "snap.json")
    model = json.loads((TASK_MODELS / "approach.json").read_text(encoding="utf-8"))
    for key, value in record.items():
        if value is None:
            del model[key]
        else:
            model[key] = value
    (tmp_path / "models" / "approach.json").write_text(json.dumps(model), encoding="utf-8")
    shutil.copy(TASKS / "estop_button_fast.task", tmp_path / "t.task")
    return tmp_path / "t.task"


def test_an_approach_model_of_this_text_or_of_no_recorded_task_gets_no_note(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Learned on this very text: nothing to say; another text of this task: a note; a
    model that records no task: none."""
    text = (TASKS / "estop_button_fast.task").read_text(encoding="utf-8")
    same = _fast(tmp_path / "same", task="estop_button_fast", task_sha256=text_sha256(text))
    _, err = _check(same, capsys)
    assert APPROACH_NOTE not in err  # the snap model's note (the plain task's) stays
    edited = _fast(tmp_path / "edited", task="estop_button_fast", task_sha256="0" * 64)
    _, err = _check(edited, capsys)
    assert (f"{APPROACH_NOTE}another text of this task (the task 'estop_button_fast' "
            "(/tmp/estop_plain/estop_button_fast_plain.task), sha256 000000000000, this "
            f"file's {text_sha256(text)[:12]}): its contact positions hold if the searches "
            "(slow_z_search, y_search, drop) are unchanged since") in err
    older = _fast(tmp_path / "older", task=None, task_file=None, task_sha256=None)
    _, err = _check(older, capsys)
    assert APPROACH_NOTE not in err


def test_a_model_recording_the_task_as_read_needs_no_file_to_know_its_twin(
        tmp_path: Path, capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    """A model recording ``task_model_sha256`` (the task as read, learn/provenance.py) of the
    .task file, whose ``task_file`` is gone (learned in another checkout): the .yaml twin,
    checked from another folder, reads as the same task (no note); an edit that changes the
    task (not its comments) is noted."""
    import dsl
    from learn.provenance import task_sha256

    text = (TASKS / "estop_button.task").read_text(encoding="utf-8")
    folder = _folder(tmp_path / "b", task="estop_button",
                     task_file="/elsewhere/tasks/estop_button.task",
                     task_sha256=text_sha256(text),
                     task_model_sha256=task_sha256(dsl.load(TASKS / "estop_button.task")))
    monkeypatch.chdir(tmp_path)
    yaml = folder / "estop_button.yaml"
    out, err = _check(yaml, capsys)
    assert "note" not in err and out.rstrip().endswith("0 warnings"), err
    task = folder / "estop_button.task"
    task.write_text(text + "# only a comment more\n", encoding="utf-8")
    out, err = _check(task, capsys)
    assert "note" not in err, err
    task.write_text(text.replace("param contact_force = 3 N", "param contact_force = 4 N"),
                    encoding="utf-8")
    _, err = _check(task, capsys)
    assert f"{NOTE}another text of this task" in err, err


def test_a_task_file_that_is_a_pipe_is_not_waited_on(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """An older model (no digest of the task as read) whose ``task_file`` is a named pipe:
    it is refused unread, never waited on (check would hang), and the twin gets a note."""
    import os

    pipe = tmp_path / "fifo.task"
    os.mkfifo(pipe)
    text = (TASKS / "estop_button.task").read_text(encoding="utf-8")
    folder = _folder(tmp_path / "b", task="estop_button", task_file=str(pipe),
                     task_sha256=text_sha256(text))
    _, err = _check(folder / "estop_button.yaml", capsys)
    assert f"{NOTE}another text of this task" in err, err
