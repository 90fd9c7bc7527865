"""docs/api.md runs: its python blocks build the shipped e-stop task, run it, save it.

The blocks are our own documentation, executed as the user would paste them (never task
text). Each is compiled with the page's file name and line numbers, so a failure points at
the line of docs/api.md.
"""

from __future__ import annotations

import re
from typing import Any

import pytest

import dsl
from snapfit.api import RunReport
from tests.api.helpers import shipped
from tests.paths import ROOT

DOC = ROOT / "docs" / "api.md"
_BLOCK = re.compile(r"^```python\n(.*?)^```", re.M | re.S)


def python_blocks(text: str) -> list[tuple[int, str]]:
    """(first line, code) of every ```python block of a markdown text."""
    return [(text.count("\n", 0, b.start(1)) + 1, b.group(1)) for b in _BLOCK.finditer(text)]


@pytest.fixture(scope="module")
def doc() -> dict[str, Any]:
    """The namespace after running every block in order."""
    ns: dict[str, Any] = {"__name__": "docs_api"}
    for first, code in python_blocks(DOC.read_text(encoding="utf-8")):
        padded = "\n" * (first - 1) + code
        exec(compile(padded, str(DOC), "exec"), ns)
    return ns


def test_doc_has_the_example_blocks() -> None:
    """The page shows the task, the run, the save and the error example."""
    assert len(python_blocks(DOC.read_text(encoding="utf-8"))) >= 5


# The one difference: a relative model path is taken from the folder of the file that names
# it, docs/ for the page and tasks/ for the shipped file; both name tasks/models/snap.json.
PAGE_MODEL, TASK_MODEL = "../tasks/models/snap.json", "models/snap.json"


def _as_shipped(json_text: str) -> str:
    assert json_text.count(PAGE_MODEL) == 1
    return json_text.replace(PAGE_MODEL, TASK_MODEL)


def test_doc_example_equals_the_shipped_task(doc: dict[str, Any]) -> None:
    """The task built in the docs is the YAML task: same JSON, same model (the model file
    named from the page's folder)."""
    task = doc["task"]
    assert _as_shipped(dsl.to_json(task)) == dsl.to_json(shipped())
    assert dsl.check(task) == []


def test_doc_example_runs_to_success(doc: dict[str, Any]) -> None:
    """run(task, seed=0) in the docs succeeds, with the CLI's summary."""
    report = doc["report"]
    assert isinstance(report, RunReport)
    assert report.success, report.result.reason
    assert doc["summary"]["success"] is True


def test_doc_error_example_prints_what_the_page_shows(doc: dict[str, Any]) -> None:
    """The error example's diagnostics point at its own lines of docs/api.md, and their
    text is the ```text block the page shows after it."""
    text = DOC.read_text(encoding="utf-8")
    lines = text.splitlines()
    problems = doc["problems"]
    assert [lines[d.pos.line - 1].split("(")[0] for d in problems] == ["down.move",
                                                                       "down.timeout"]
    assert all(d.pos.file == str(DOC) for d in problems)
    shown = text.split("prints\n\n```text\n", 1)[1].split("```", 1)[0]
    rendered = "\n".join(d.render() for d in problems).replace(str(DOC), "docs/api.md")
    assert rendered + "\n" == shown


def test_doc_save_block(doc: dict[str, Any]) -> None:
    """The save block writes both syntaxes, each loading back to the shipped task."""
    assert _as_shipped(dsl.to_json(dsl.load(doc["saved_yaml"]))) == dsl.to_json(shipped())
    assert _as_shipped(dsl.to_json(dsl.load(doc["saved_task"]))) == dsl.to_json(shipped())


def test_the_types_the_page_names_at_dsl_model_are_there() -> None:
    """Every ``dsl.model.NAME`` the page names is a class there: the section types are
    defined in their own modules (dsl.robot_spec, dsl.scene_spec, dsl.chains), and
    dsl.model keeps the names the page documents."""
    import dsl.model

    named = set(re.findall(r"`dsl\.model\.(\w+)`", DOC.read_text(encoding="utf-8")))
    assert {"RobotSpec", "Limits", "Distribution", "Translate", "Task"} <= named
    for name in sorted(named):
        assert isinstance(getattr(dsl.model, name, None), type), name
        assert name in dsl.model.__all__, name
