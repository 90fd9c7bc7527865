"""``move OUT at V profile "FILE"``: a guarded motion that names its learned approach
profile, read in both syntaxes and the builder into one constraint, written back as it was
read (``fmt`` in both directions), in the schema, listed by ``explain``, and refused with a
position when it names no file or stands on another mode."""

from __future__ import annotations

from pathlib import Path

import jsonschema
import pytest
import yaml

import dsl
from dsl import model as m
from dsl.builder.task import TaskBuilder as TextBuilder
from dsl.control_modes import VelocityMode
from dsl.errors import SourcePos, TaskFileError
from snapfit.api import mm_s, s, time_in_state
from snapfit.cli import main
from tests.api.helpers import next_line, small_task

ROOT = Path(__file__).resolve().parents[2]
FAST = ROOT / "tasks" / "estop_button_fast.task"
NAMED = 'move y at -12 mm/s profile "models/approach.json"'


def _y(task: m.Task) -> VelocityMode:
    c = task.states["y_search"].constraints["y"]
    assert isinstance(c, VelocityMode)
    return c


def test_both_syntaxes_read_one_constraint_and_keep_where_the_path_is() -> None:
    """The shipped .task and its YAML twin: the same constraint, the path's position kept
    (at the quote in .task, at the value in YAML) but no part of the model's JSON."""
    task, twin = dsl.load(FAST), dsl.load(FAST.with_suffix(".yaml"))
    assert _y(task) == _y(twin)
    assert (_y(task).profile, _y(task).velocity_si) == ("models/approach.json", -0.012)
    line = FAST.read_text(encoding="utf-8").splitlines().index(f"    {NAMED}") + 1
    assert _y(task).profile_pos == SourcePos(str(FAST), line, 32)
    assert _y(twin).profile_pos is not None and _y(twin).profile_pos.line > 1
    assert task.to_json_dict()["states"]["y_search"]["constraints"]["y"] == {
        "mode": "velocity", "velocity_si": -0.012, "profile": "models/approach.json"}


def test_without_a_profile_the_json_is_as_before() -> None:
    """A velocity without a profile keeps its JSON form (no "profile": null)."""
    plain = dsl.load(ROOT / "tasks" / "estop_button.task").to_json_dict()
    assert plain["states"]["y_search"]["constraints"]["y"] == {
        "mode": "velocity", "velocity_si": -0.012}


def test_the_builder_names_the_profile_too() -> None:
    """``move(out, v, profile=...)``: the same constraint, at the call's line."""
    # dsl's builder, which reads no file: models/approach.json is named, not read (the
    # snapfit.api builder would refuse it: no such file beside tests/api/helpers.py).
    t, (x, y, *rest) = small_task(TextBuilder)
    st = t.state("a")
    line = next_line()
    st.move(y, -12 * mm_s, profile="models/approach.json")
    st.hold(x, *rest)
    st.until(time_in_state > 1 * s, "done")
    st.timeout(2 * s, "failed")
    t.initial(st)
    built = t.build().states["a"].constraints["y"]
    assert isinstance(built, VelocityMode)
    assert built == _y(dsl.load(FAST)).model_copy(update={"pos": built.pos})
    assert built.profile_pos is not None
    assert (built.profile_pos.file, built.profile_pos.line) == (__file__, line)


@pytest.mark.parametrize("to", ["task", "yaml"])
def test_fmt_writes_the_profile_back(to: str, tmp_path: Path,
                                     capsys: pytest.CaptureFixture[str]) -> None:
    """fmt to either syntax and back reads to the same task, profile included."""
    for source in (FAST, FAST.with_suffix(".yaml")):
        out = tmp_path / f"{source.suffix[1:]}-to.{to}"
        assert main(["fmt", "--to", to, str(source), "-o", str(out)]) == 0
        again = dsl.load(out)
        assert again == dsl.load(source).model_copy(update={"task": again.task})
        assert _y(again).profile == "models/approach.json"
    text = (tmp_path / f"task-to.{to}").read_text(encoding="utf-8")
    assert (NAMED in text) if to == "task" else (
        "y: {velocity: -12 mm/s, profile: models/approach.json}" in text)
    capsys.readouterr()


def test_the_schema_takes_the_profile_on_a_velocity_only() -> None:
    schema = dsl.task_schema()
    v = jsonschema.Draft202012Validator(schema)
    data = yaml.safe_load(FAST.with_suffix(".yaml").read_text(encoding="utf-8"))
    assert list(v.iter_errors(data)) == []
    data["states"]["push"]["constraints"]["z"]["profile"] = "models/approach.json"
    assert list(v.iter_errors(data))


@pytest.mark.parametrize(("syntax", "old", "new", "words"), [
    ("task", NAMED, 'move y at -12 mm/s profile ""', "the profile names no model file"),
    ("task", NAMED, 'move y at -12 mm/s profile', "expected a name, a text in double quotes"),
    ("task", "force z contact_force gain contact_gain\n    hold x phi theta psi\n"
     "    until Fy",
     'force z contact_force gain contact_gain profile "m.json"\n    hold x phi theta psi\n'
     "    until Fy", "profile"),
    ("yaml", "y: {velocity: -12 mm/s, profile: models/approach.json}",
     "y: {velocity: -12 mm/s, profile: ' '}", "the profile names no model file"),
    ("yaml", "y: {velocity: -12 mm/s, profile: models/approach.json}",
     "y: {position: 3 mm, profile: models/approach.json}", "unknown key 'profile'"),
])
def test_a_bad_profile_is_a_positioned_error(syntax: str, old: str, new: str, words: str,
                                             tmp_path: Path) -> None:
    source = FAST if syntax == "task" else FAST.with_suffix(".yaml")
    text = source.read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / source.name
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    with pytest.raises(TaskFileError) as info:
        dsl.load(path)
    d = info.value.diagnostics[0]
    assert words in d.render()
    assert d.pos is not None and d.pos.file == str(path) and d.pos.line > 1


def test_explain_lists_each_profile(capsys: pytest.CaptureFixture[str]) -> None:
    """explain shows the profile on the constraint and a line per profiled search."""
    assert main(["explain", str(FAST)]) == 0
    out = capsys.readouterr().out
    assert "-12 mm/s (profile models/approach.json)" in out
    section = out.split("approach profiles (move ... profile, docs/approach.md)\n")[1]
    lines = section.split("\n\n")[0].splitlines()
    assert [ln.split()[0] for ln in lines] == ["slow_z_search", "y_search", "drop"]
    assert "y_search y (models/approach.json): 36.00 mm/s until y = 3.24 mm, then " \
           "12.00 mm/s" in lines[1]
