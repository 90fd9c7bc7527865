"""``assembly-run learn observation`` and ``assembly-run design`` end to end on SYNTHETIC
trials (tests/learn/data/synthetic_peg_dataset.jsonl, made by tests/learn/synthetic_peg.py
with per_pair=3, seed=1, samples=10, digits=3): the files they write, what they print, and
exit 2 with the file and line for bad input."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
import yaml

import dsl
from dsl.observation_model import load
from snapfit.cli import main
from snapfit.design_command import tree_span
from tests.no_hang import within

DATA = Path(__file__).parent / "data" / "synthetic_peg_dataset.jsonl"
TASK = Path(__file__).parents[2] / "tasks" / "peg_elements.task"  # declares all five


@pytest.fixture(scope="module")
def model_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("model") / "peg.json"
    assert main(["learn", "observation", "--from", str(DATA), "--out", str(out)]) == 0
    return out


def test_learning_writes_the_model_and_its_pictures(model_path: Path) -> None:
    model = load(model_path)
    assert set(model.elements) == {"Downward", "Left", "Right"}
    assert all(e.loocv_accuracy >= 0.95 for e in model.elements.values())
    for name in ("peg_transitions.png", "peg_clusters.png"):
        assert (model_path.parent / name).read_bytes()[:4] == b"\x89PNG"


def test_learning_prints_json_figures(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                      ) -> None:
    assert main(["learn", "observation", "--from", str(DATA), "--out",
                 str(tmp_path / "m.json"), "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    down = figures["elements"]["Downward"]
    assert down["clusters"] == 2 and down["distinction_rate"] == 1.0
    assert sum(map(sum, down["confusion"]["matrix"])) == 18
    assert figures["initial_belief"] == {"S1": 0.25, "S2": 0.25, "S4": 0.25, "S12": 0.25}


def test_two_datasets_are_learned_together(tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    """--from twice (a preparation and its tree runs): the trials of both, the concept of
    the first that has one; datasets of other channels are refused (exit 2, both named)."""
    lines = DATA.read_text().splitlines()
    second = tmp_path / "tree_runs.jsonl"
    head = {k: v for k, v in json.loads(lines[0]).items() if k != "initial_concept"}
    second.write_text("\n".join([json.dumps(head), *lines[1:]]) + "\n")
    assert main(["learn", "observation", "--from", str(DATA), "--from", str(second),
                 "--out", str(tmp_path / "m.json"), "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert sum(map(sum, figures["elements"]["Downward"]["confusion"]["matrix"])) == 36
    assert figures["initial_belief"] == {"S1": 0.25, "S2": 0.25, "S4": 0.25, "S12": 0.25}
    other = tmp_path / "other.jsonl"
    other.write_text("\n".join([json.dumps({**head, "channels": ["Fy"]}), *lines[1:]]) + "\n")
    assert main(["learn", "observation", "--from", str(DATA), "--from", str(other),
                 "--out", str(tmp_path / "m2.json")]) == 2
    err = capsys.readouterr().err
    assert str(other) in err and str(DATA) in err and "channels" in err
    assert not (tmp_path / "m2.json").exists()


def _broken(tmp_path: Path, line: int, edit: str) -> Path:
    lines = DATA.read_text().splitlines()
    if edit == "drop-series":
        row = json.loads(lines[line - 1])
        del row["series"]
        lines[line - 1] = json.dumps(row)
    elif edit == "garbage":
        lines[line - 1] = "{not json"
    elif edit == "format":
        lines[0] = json.dumps({**json.loads(lines[0]), "format": "other"})
    elif edit == "version-true":  # JSON true is Python's True, which equals 1
        lines[0] = json.dumps({**json.loads(lines[0]), "version": True})
    elif edit == "nan":
        row = json.loads(lines[line - 1])
        row["series"]["Fz"][0] = "x"
        lines[line - 1] = json.dumps(row)
    path = tmp_path / "bad.jsonl"
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize(("line", "edit", "says"), [
    (3, "drop-series", ":3: missing key 'series'"),
    (5, "garbage", ":5: not JSON"),
    (1, "format", ":1: not a peg dataset (format must be 'snapfit.peg_dataset')"),
    (1, "version-true", ":1: peg dataset version true is not supported (this snapfit reads "
                        "version 1)"),
    (4, "nan", ":4: series.Fz holds a value that is not a number"),
])
def test_a_bad_dataset_exits_2_naming_the_line(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                               line: int, edit: str, says: str) -> None:
    bad = _broken(tmp_path, line, edit)
    code = main(["learn", "observation", "--from", str(bad), "--out", str(tmp_path / "m.json")])
    err = capsys.readouterr().err
    assert code == 2 and f"{bad}{says}" in err and "Traceback" not in err
    assert not (tmp_path / "m.json").exists()


def test_a_dataset_that_is_a_pipe_exits_2_before_it_is_opened(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A FIFO given as the dataset blocked the read for ever (no writer comes)."""
    fifo = tmp_path / "d.jsonl"
    os.mkfifo(fifo)
    with within(10):
        code = main(["learn", "observation", "--from", str(fifo), "--out",
                     str(tmp_path / "m.json")])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err
    assert f"{fifo}: not a regular file (a pipe or a device is never read)" in err


def test_learning_never_overwrites(model_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["learn", "observation", "--from", str(DATA), "--out", str(model_path)])
    assert code == 2 and "exists" in capsys.readouterr().err


def test_design_writes_the_tree_and_reports_it(model_path: Path, tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "tree.json"
    assert main(["design", str(TASK), "--observations", str(model_path), "-o", str(out),
                 "--graph", str(tmp_path / "tree.png")]) == 0
    assert (tmp_path / "tree.png").read_bytes()[:4] == b"\x89PNG"
    printed = capsys.readouterr().out
    tree = json.loads(out.read_text())
    assert tree["format"] == "snapfit.task_tree" and tree["element"] == "Downward"
    assert tree["initial_belief"] == {"S1": 0.25, "S12": 0.25, "S2": 0.25, "S4": 0.25}
    assert tree["design"]["depth"] == 4 and tree["design"]["expected_elements"] == 2.25
    assert "depth 4 (bound 8), expected elements 2.25" in printed and "stuck 0.0" in printed
    assert out.with_suffix(".txt").read_text().splitlines()[1] == "Downward"
    assert f"wrote {out}, {out.with_suffix('.txt')}, {tmp_path / 'tree.png'}" in printed


def test_design_weights_and_belief_from_the_command_line(
        model_path: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "t.json"
    assert main(["design", str(TASK), "--observations", str(model_path), "--weights", "0,1",
                 "--initial-belief", "S1=1", "-o", str(out), "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert figures["depth"] == 2 and figures["expected_elements"] == 2.0
    assert json.loads(out.read_text())["element"] == "Right"


@pytest.mark.parametrize(("extra", "says"), [
    (["--depth", "0"], "--depth must be >= 1"),
    (["--initial-belief", "S1"], "is not STATE=WEIGHT"),
    (["--weights=-1,1"], "weights must be finite and >= 0"),
    (["--weights=inf,1"], "weights must be finite and >= 0"),
    (["--initial-belief", "S1=inf"], "is not STATE=WEIGHT (a finite weight >= 0)"),
    (["--initial-belief", "S1=1,S1=2"], "'S1' is given twice"),
    (["--initial-belief", "S99=1"], "no trial of"),  # a state the trials never started from
    (["-o", "tree.png"], "the tree is written as .task or .yaml"),  # the last -o counts
    (["-o", "/no/such/folder/t.json"], "no folder /no/such/folder"),  # before any work
])
def test_design_refuses_bad_options(model_path: Path, tmp_path: Path,
                                    capsys: pytest.CaptureFixture[str], extra: list[str],
                                    says: str) -> None:
    argv = ["design", str(TASK), "--observations", str(model_path), "-o",
            str(tmp_path / "t.json"), *extra]
    try:
        code = main(argv)
    except SystemExit as e:  # argparse's own check of --weights
        code = int(str(e.code))
    assert code == 2 and says in capsys.readouterr().err


def test_design_refuses_a_bad_model_and_a_bad_task(
        tmp_path: Path, model_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "m.json"
    bad.write_text('{"format": "snapfit.observation_model", "version": 1, "task": 3}')
    code = main(["design", str(TASK), "--observations", str(bad), "-o", str(tmp_path / "t.json")])
    assert code == 2 and f"{bad}: " in capsys.readouterr().err
    task = tmp_path / "bad.task"
    task.write_text("task x\nnonsense here\n")
    code = main(["design", str(task), "--observations", str(model_path), "-o",
                 str(tmp_path / "t.json")])
    assert code == 2 and "bad.task:" in capsys.readouterr().err


def test_a_model_without_initial_concept_needs_one(
        tmp_path: Path, model_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = json.loads(model_path.read_text())
    data["initial_belief"] = {}
    empty = tmp_path / "empty.json"
    empty.write_text(json.dumps(data))
    code = main(["design", str(TASK), "--observations", str(empty), "-o",
                 str(tmp_path / "t.json")])
    assert code == 2 and "give --initial-belief" in capsys.readouterr().err


def test_design_writes_the_tree_into_a_new_task_file(
        model_path: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # peg_elements has no tree yet: the tree is appended, the rest kept as written. (That
    # the block parses is the elements syntax's to check, where it exists.)
    out = tmp_path / "with_tree.task"
    assert main(["design", str(TASK), "--observations", str(model_path), "-o", str(out)]) == 0
    text = out.read_text()
    assert text.startswith(TASK.read_text().rstrip("\n"))
    block = text[len(TASK.read_text().rstrip("\n")):].strip().splitlines()
    assert block[0].startswith("# Designed by assembly-run design")
    rel = Path(os.path.relpath(model_path, tmp_path)).as_posix()
    assert block[1:4] == [f'tree observations "{rel}":',
                          "    belief S1 0.25, S12 0.25, S2 0.25, S4 0.25", "    Downward:"]
    assert sum(1 for line in block if line.endswith("-> success")) == 3
    assert dsl.load(out).tree is not None  # the written block reads back as the tree
    # YAML from a YAML file; a syntax other than FILE's is refused.
    yout = tmp_path / "yaml_tree.yaml"
    assert main(["design", str(TASK.with_suffix(".yaml")), "--observations", str(model_path),
                 "-o", str(yout)]) == 0
    tree = yaml.safe_load(yout.read_text())["tree"]
    assert tree["root"]["element"] == "Downward" and tree["initial_belief"]["S4"] == 0.25
    code = main(["design", str(TASK), "--observations", str(model_path), "-o",
                 str(tmp_path / "x.yaml")])
    assert code == 2 and "assembly-run fmt" in capsys.readouterr().err


def test_an_existing_tree_section_is_replaced_in_place() -> None:
    text = "task t v1\n\nstate a:\n    hold x\n\ntree:\n    Downward:\n\n        c1 -> success\n" \
           "# after\nfinal done success\n"
    start, end = tree_span(text) or (0, 0)
    assert text[start:end] == "tree:\n    Downward:\n\n        c1 -> success\n"
    assert text[end:] == "# after\nfinal done success\n"
    assert tree_span("task t v1\nstate tree_like:\n") is None
    # The comment an earlier design put on top is the section's own: replaced, not
    # stacked; another comment above it stays.
    made = "# keep\n# Designed by assembly-run design --weights 1,1: old\ntree:\n    Downward:\n"
    start, _ = tree_span(made) or (0, 0)
    assert made[:start] == "# keep\n"


def test_a_model_in_which_no_trial_reached_the_goal_is_refused(
        tmp_path: Path, model_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = json.loads(model_path.read_text())
    data["goal"] = "S99"
    other = tmp_path / "other_goal.json"
    other.write_text(json.dumps(data))
    code = main(["design", str(TASK), "--observations", str(other), "-o",
                 str(tmp_path / "t.json")])
    assert code == 2 and "goal: no trial reached 'S99'" in capsys.readouterr().err


def test_learning_with_a_goal_no_trial_reached_is_refused_before_a_model_is_written(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--goal Sfoo wrote a model (exit 0) that only design refused later."""
    out = tmp_path / "m.json"
    assert main(["learn", "observation", "--from", str(DATA), "--out", str(out),
                 "--goal", "S19"]) == 2
    err = capsys.readouterr().err
    assert ("--goal S19: no trial of the dataset ended there (did you mean 'S1'?); they "
            "ended in S1, S2, S4, S7, S8, S12, S18") in err, err
    assert not out.exists()


@pytest.mark.parametrize("argv", [["design", "--help"], ["learn", "observation", "--help"]])
def test_the_commands_answer_help(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 0
    assert capsys.readouterr().out.startswith(f"usage: assembly-run {' '.join(argv[:-1])}")
