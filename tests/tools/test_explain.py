"""assembly-run explain: the operator's text (pinned), and the state graph as picture + Mermaid."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import dsl
from snapfit.cli import main
from snapfit.graph import mermaid_text, state_graph
from tests.golden import assert_golden

ROOT = Path(__file__).resolve().parents[2]
ESTOP = "tasks/estop_button.yaml"


def test_explain_text_of_the_shipped_task_is_pinned(monkeypatch: pytest.MonkeyPatch,
                                                    capsys: pytest.CaptureFixture[str],
                                                    request: pytest.FixtureRequest) -> None:
    """Chains, constraint tables, transitions and warnings of estop_button, as printed."""
    monkeypatch.chdir(ROOT)
    assert main(["explain", ESTOP]) == 0
    assert_golden("tools/explain_estop_button.txt", capsys.readouterr().out, request)


def test_explain_shows_warnings_with_positions(monkeypatch: pytest.MonkeyPatch,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    """A warning is printed with file:line:col and its source line, in the explain text."""
    monkeypatch.chdir(ROOT)
    assert main(["explain", "tests/bad_tasks/warn_unreachable_state.yaml"]) == 0
    out = capsys.readouterr().out
    assert "warnings: 1" in out
    assert re.search(r"warn_unreachable_state\.yaml:\d+:\d+: warning: state 'spare' is "
                     "unreachable", out)


def test_explain_of_a_bad_file_is_bad_input(capsys: pytest.CaptureFixture[str]) -> None:
    """An invalid file: its diagnostics on stderr, exit 2."""
    assert main(["explain", str(ROOT / "tests" / "bad_tasks" / "unknown_state.yaml")]) == 2
    assert "error:" in capsys.readouterr().err


@pytest.mark.parametrize("suffix", [".png", ".svg"])
def test_graph_writes_the_picture_and_the_mermaid_text(suffix: str, tmp_path: Path) -> None:
    """--graph PATH writes PATH (PNG or SVG by extension) and PATH.mmd beside it."""
    picture = tmp_path / f"states{suffix}"
    assert main(["explain", str(ROOT / ESTOP), "--graph", str(picture)]) == 0
    head = picture.read_bytes()[:200]
    assert head.startswith(b"\x89PNG") if suffix == ".png" else b"<svg" in head
    assert picture.with_suffix(".mmd").exists()


def test_mermaid_text_has_every_state_and_edge(tmp_path: Path) -> None:
    """Every state, every final state and every exit (until, timeout, fail_if) is a line."""
    task = dsl.load(ROOT / ESTOP)
    picture = tmp_path / "g.png"
    assert main(["explain", str(ROOT / ESTOP), "--graph", str(picture)]) == 0
    text = picture.with_suffix(".mmd").read_text()
    assert text == mermaid_text(state_graph(task))
    assert text.startswith("stateDiagram-v2\n")
    assert f"[*] --> {task.initial}\n" in text
    for name in [*task.states, *task.final]:
        assert re.search(rf"^\s+{name} --> ", text, re.M), name
    lines = text.splitlines()
    for name, st in task.states.items():
        targets = [t.target for t in st.transitions]
        targets += [st.timeout.target] if st.timeout is not None else []
        targets += [st.on_failure] if st.fail_if and st.on_failure is not None else []
        edges = [ln for ln in lines if ln.strip().startswith(f"{name} --> ")]
        assert sorted(ln.split()[2] for ln in edges) == sorted(targets), name
    for final in task.final:
        assert f"    {final} --> [*]" in lines


def test_graph_never_overwrites(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """An existing picture or .mmd is left alone: exit 2 before anything is written. The
    .mmd the user did not name is said to be the graph's Mermaid text (a PNG after an SVG
    of one name was refused as 'g.mmd: exists', a file the user never named)."""
    picture = tmp_path / "g.svg"
    (tmp_path / "g.mmd").write_text("mine")
    assert main(["explain", str(ROOT / ESTOP), "--graph", str(picture)]) == 2
    assert (f"--graph {picture}: it also writes {tmp_path / 'g.mmd'} (the graph's Mermaid "
            f"text), which exists") in capsys.readouterr().err
    assert (tmp_path / "g.mmd").read_text() == "mine" and not picture.exists()


def test_graph_with_an_unknown_picture_format_is_refused(tmp_path: Path) -> None:
    """--graph x.pdf: exit 2, no file written."""
    assert main(["explain", str(ROOT / ESTOP), "--graph", str(tmp_path / "g.pdf")]) == 2
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="no /proc on this system")
def test_graph_into_a_folder_that_takes_no_file_prints_nothing(
        capsys: pytest.CaptureFixture[str]) -> None:
    """--graph /proc/x.png printed the whole explanation, then failed "cannot write
    /proc/x.png": the folder is tried before anything is printed (exit 2, stdout empty)."""
    assert main(["explain", str(ROOT / ESTOP), "--graph", "/proc/x.png"]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert "cannot write /proc/x.png: the folder /proc takes no new file" in err


def test_a_graph_that_fails_to_be_written_is_the_only_output(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    """A write that fails after the checks (a disk filled meanwhile): the error alone, not
    after the explanation."""
    import matplotlib.figure

    def full(*args: object, **kwargs: object) -> None:
        raise OSError(28, "No space left on device", str(tmp_path / "g.png"))

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", full)
    assert main(["explain", str(ROOT / ESTOP), "--graph", str(tmp_path / "g.png")]) == 2
    out, err = capsys.readouterr()
    assert out == "" and "No space left on device" in err
