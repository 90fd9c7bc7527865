"""assembly-run fmt: conversion both ways without loss, and -o never overwrites a file."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import dsl
from snapfit.cli import main

ROOT = Path(__file__).resolve().parents[2]
TASK_FILES = sorted(p for p in (ROOT / "tasks").iterdir() if p.suffix in (".yaml", ".task"))
ESTOP = ROOT / "tasks" / "estop_button.yaml"


def _convert(path: Path, to: str, out: Path) -> Path:
    assert main(["fmt", str(path), "--to", to, "-o", str(out)]) == 0
    return out


@pytest.mark.parametrize("path", TASK_FILES, ids=lambda p: p.name)
def test_converting_to_the_other_syntax_and_back_keeps_the_model(path: Path,
                                                                 tmp_path: Path) -> None:
    """Every file in tasks/: converted to the other syntax, parsed back, the same to_json."""
    to = "task" if path.suffix == ".yaml" else "yaml"
    out = _convert(path, to, tmp_path / f"converted.{to}")
    assert dsl.to_json(dsl.load(out)) == dsl.to_json(dsl.load(path))


@pytest.mark.parametrize("path", [p for p in TASK_FILES if p.suffix == ".yaml"],
                         ids=lambda p: p.name)
def test_yaml_to_yaml_is_canonical_and_lossless(path: Path, tmp_path: Path) -> None:
    """fmt X.yaml --to yaml gives the same model, and formatting that again changes nothing."""
    first = _convert(path, "yaml", tmp_path / "a.yaml")
    second = _convert(first, "yaml", tmp_path / "b.yaml")
    assert dsl.to_json(dsl.load(first)) == dsl.to_json(dsl.load(path))
    assert second.read_text() == first.read_text()


def test_fmt_prints_on_stdout_without_o(capsys: pytest.CaptureFixture[str]) -> None:
    """Without -o the converted text is the whole of stdout."""
    assert main(["fmt", str(ESTOP), "--to", "yaml"]) == 0
    assert capsys.readouterr().out == dsl.write_yaml(dsl.load(ESTOP))


def test_o_never_overwrites_an_existing_file(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    """-o onto an existing file: exit 2, a message naming it, the file untouched."""
    existing = tmp_path / "mine.yaml"
    existing.write_text("my notes\n")
    assert main(["fmt", str(ESTOP), "--to", "yaml", "-o", str(existing)]) == 2
    assert "exists" in capsys.readouterr().err
    assert existing.read_text() == "my notes\n"


def test_o_onto_the_input_itself_is_refused(tmp_path: Path) -> None:
    """Not even the file being reformatted is overwritten: nothing the user had is lost."""
    mine = tmp_path / "task.yaml"
    mine.write_text(ESTOP.read_text())
    assert main(["fmt", str(mine), "--to", "yaml", "-o", str(mine)]) == 2
    assert mine.read_text() == ESTOP.read_text()


def test_a_bad_input_file_is_reported_and_nothing_written(tmp_path: Path,
                                                          capsys: pytest.CaptureFixture[str]
                                                          ) -> None:
    """fmt on an invalid task: the diagnostics, exit 2, no output file."""
    out = tmp_path / "out.yaml"
    bad = ROOT / "tests" / "bad_tasks" / "unknown_key.yaml"
    assert main(["fmt", str(bad), "--to", "yaml", "-o", str(out)]) == 2
    assert "unknown key 'filter_windwo'" in capsys.readouterr().err
    assert not out.exists()


def test_fmt_task_to_task_keeps_comments(tmp_path: Path) -> None:
    """fmt X.task --to task reformats through dsl.format_task, which keeps comments."""
    task_text = dsl.write_task(dsl.load(ESTOP))
    src = tmp_path / "t.task"
    src.write_text("# kept: a note for the operator\n" + task_text)
    out = _convert(src, "task", tmp_path / "u.task")
    assert "# kept: a note for the operator" in out.read_text()
    assert dsl.to_json(dsl.load(out)) == dsl.to_json(dsl.load(ESTOP))


def test_a_conversion_that_drops_comments_says_so(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    """--to yaml (and a YAML file --to task) writes from the parsed task: a note counts the
    comment lines not written; .task --to task keeps them and says nothing; a file with no
    comment gets no note."""
    src = tmp_path / "t.task"
    src.write_text("# one\n  # two\nparam p = 1 N  # three\n" + dsl.write_task(dsl.load(ESTOP)))
    _convert(src, "yaml", tmp_path / "u.yaml")
    assert (f"note: {src}'s comments (3 comment lines) are not in the yaml text written: fmt "
            "keeps comments only from a .task file to the .task syntax") in capsys.readouterr().err
    _convert(src, "task", tmp_path / "v.task")
    assert "note" not in capsys.readouterr().err
    _convert(tmp_path / "u.yaml", "task", tmp_path / "w.task")
    assert "note" not in capsys.readouterr().err  # the YAML written has no comment


def test_fmt_to_yaml_and_back_keeps_every_parameter_name(tmp_path: Path,
                                                         request: pytest.FixtureRequest) -> None:
    """estop_button.task -> YAML -> .task: both texts pinned, every parameter declared and
    used by name in each (none is written out as its number), the model unchanged."""
    from tests.golden import assert_golden

    source = ROOT / "tasks" / "estop_button.task"
    as_yaml = _convert(source, "yaml", tmp_path / "estop.yaml")
    back = _convert(as_yaml, "task", tmp_path / "estop.task")
    assert_golden("tools/fmt_estop_button.yaml", as_yaml.read_text(), request)
    assert_golden("tools/fmt_estop_button_back.task", back.read_text(), request)
    shipped = dsl.load(source)
    assert dsl.to_json(dsl.load(back)) == dsl.to_json(shipped)
    assert set(shipped.params) == {"contact_force", "contact_gain", "level_speed",
                                   "push_force", "lean_torque"}
    for text in (as_yaml.read_text(), back.read_text()):
        for name in shipped.params:
            assert text.count(name) >= 2, name  # declared, and used
        assert re.search(r"\bgain:? 1 mm/s/N", text) is None  # no use as a number


def test_o_into_another_folder_warns_of_each_model_file_not_beside_it(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The relative model paths are kept as written and read from the new file's folder:
    fmt still writes the file (exit 0) and warns, with check's message at the new file's
    line, for the one not there; written beside its models, no warning."""
    out = tmp_path / "peg.yaml"
    assert main(["fmt", str(ROOT / "tasks" / "peg_in_hole.task"), "--to", "yaml",
                 "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert out.is_file()
    assert f"{out}:" in err and ("warning: observation model 'models/peg_observation.json': "
                                 f"no file at {tmp_path / 'models' / 'peg_observation.json'}"
                                 in err)
    assert f"{out}: warning: the task names files relative to its own folder" in err
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "peg_observation.json").write_bytes(
        (ROOT / "tasks" / "models" / "peg_observation.json").read_bytes())
    assert main(["fmt", str(ROOT / "tasks" / "peg_in_hole.task"), "--to", "yaml",
                 "-o", str(tmp_path / "beside.yaml")]) == 0
    assert "warning" not in capsys.readouterr().err


def test_o_reads_no_model_file_only_looks_where_they_are(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """fmt -o read every model file (and compiled an arm file) to find which were missing
    beside the new file: a broken one beside the source silenced every warning, and a
    broken one beside the new file was warned of as "not beside" it, with the reader's
    "not JSON". A conversion needs only where they are: a broken model converts as any
    other file (exit 0), and the warning is about the file that is not there."""
    src = tmp_path / "src"
    (src / "models").mkdir(parents=True)
    task = src / "estop_button.task"
    task.write_text((ROOT / "tasks" / "estop_button.task").read_text())
    (src / "models" / "snap.json").write_text("{broken")
    far = tmp_path / "far"
    far.mkdir()
    assert main(["fmt", str(task), "--to", "yaml", "-o", str(far / "e.yaml")]) == 0
    err = capsys.readouterr().err
    assert f"{far / 'e.yaml'}:" in err and "warning: snap model 'models/snap.json': no file " \
        f"at {far / 'models' / 'snap.json'}" in err
    assert "not JSON" not in err
    (far / "models").mkdir()
    (far / "models" / "snap.json").write_text("[]")  # there, if no model: check's to say
    assert main(["fmt", str(task), "--to", "yaml", "-o", str(far / "e2.yaml")]) == 0
    assert "warning" not in capsys.readouterr().err
