"""dsl.free_outputs and the ``free`` statement: an output a state gives no constraint is
either named free on purpose or warned of; both syntaxes, the writers and the builder agree."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

import dsl
from dsl.errors import Diagnostic, TaskFileError, TaskWarning
from snapfit.api import s
from tests.api.helpers import holding, small_task

ROOT = Path(__file__).resolve().parents[2]
BASE = (ROOT / "tests" / "bad_tasks" / "warn_output_left_out_task.task").read_text()
# The corpus file leaves psi out of 'search'; these are its states with psi said free.
FREE = BASE.replace("    move z at -8 mm/s\n", "    move z at -8 mm/s\n    free psi\n")


def _warnings(text: str, syntax: str = "task") -> list[dsl.Diagnostic]:
    return dsl.load_with_warnings(text, f"t.{syntax}", syntax)[1]


def _errors(text: str, syntax: str = "task") -> list[dsl.Diagnostic]:
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, f"t.{syntax}", syntax)
    return e.value.diagnostics


def test_an_output_left_out_is_warned_of_and_free_silences_it() -> None:
    """'search' holds x y phi theta and moves z: psi drifts, a warning at the state with
    the two ways out; 'free psi' says it is meant, and the warning goes."""
    [w] = _warnings(BASE)
    assert w.key_path == "states.search" and w.severity == "warning"
    assert w.message == ("state 'search' gives 'psi' no constraint: nothing holds it, so it "
                         "drifts wherever the other outputs' motions take the tool")
    assert w.hint == ("write 'hold psi' to keep it still, or 'free psi' if that is meant "
                      "(YAML: free: [psi])")
    assert _warnings(FREE) == []
    assert dsl.load_text(FREE, "t.task", "task").states["search"].free == ("psi",)


def test_the_writers_round_trip_free_and_yaml_reads_it_alike() -> None:
    """write_yaml and write_task keep the free list; the YAML reads to the same model."""
    task = dsl.load_text(FREE, "t.task", "task")
    yaml_text = dsl.write_yaml(task)
    assert "    free: [psi]\n" in yaml_text
    again = dsl.load_text(yaml_text, "t.yaml")
    assert json.loads(dsl.to_json(again)) == json.loads(dsl.to_json(task))
    assert "    free psi\n" in dsl.write_task(again)
    # A state without a free list writes none (the golden JSON of such tasks is unchanged).
    assert '"free"' not in dsl.to_json(dsl.load_text(BASE, "t.task", "task"))


def test_an_output_every_state_leaves_out_is_one_warning_at_the_output() -> None:
    """Without x in any state, one warning at the output (not one per state)."""
    text = BASE.replace("    hold x y phi theta\n", "    hold y phi theta\n")
    warnings = _warnings(text)
    assert [w.key_path for w in warnings] == ["outputs.x", "states.search"]
    assert warnings[0].message.startswith("every state gives 'x' no constraint")
    assert warnings[0].hint.endswith(" in each state, or remove the output")


@pytest.mark.parametrize(("edit", "says", "word"), [
    ("free pssi", "unknown output 'pssi' (did you mean 'psi'?)", "pssi"),
    ("free psi x", "'x' is both free and constrained in state 'search' (first at line 27)",
     "x"),
    ("free psi psi", "'psi' is named free twice in state 'search' (first at line 29)", "psi"),
])
def test_bad_free_names_are_errors_at_the_name(edit: str, says: str, word: str) -> None:
    """A free name that is no output, one the state constrains, or one given twice."""
    text = FREE.replace("    free psi\n", f"    {edit}\n")
    [d] = _errors(text)
    assert d.message.startswith(says), d.message
    assert d.pos is not None and d.source_line is not None
    assert d.source_line[d.pos.col - 1:].startswith(word) and d.pos.col > 9


def test_yaml_refuses_free_inside_constraints_and_a_constrained_free_name() -> None:
    """'psi: free' in constraints says where free goes; free: [psi, theta] with theta held
    is refused at 'theta'."""
    yaml_text = dsl.write_yaml(dsl.load_text(FREE, "t.task", "task"))
    [d] = _errors(yaml_text.replace("    free: [psi]\n", "").replace(
        "      theta: hold\n    until:\n      - \"Fz", "      theta: hold\n      psi: free\n"
        "    until:\n      - \"Fz"), "yaml")
    assert d.message.startswith("'free' is not a constraint") and d.hint == (
        "e.g. 'free: [psi]' beside 'constraints:'")
    [d] = _errors(yaml_text.replace("free: [psi]", "free: [psi, theta]"), "yaml")
    assert d.key_path == "states.search.free[1]"
    assert d.source_line is not None and d.pos is not None
    assert d.source_line[d.pos.col - 1:].startswith("theta]")


def test_the_builder_says_free_as_the_files_do() -> None:
    """StateBuilder.free(): the model's free list, no warning; without it, the warning."""
    for say_free in (True, False):
        t, outs = small_task()
        a = holding(t, "a", outs[1:])
        if say_free:
            a.free(outs[0])
        a.timeout(2 * s, "failed")
        t.initial(a)
        if say_free:
            assert t.build().states["a"].free == ("x",) and t.warnings == []
        else:
            with pytest.warns(TaskWarning, match="state 'a' gives 'x' no constraint"):
                t.build()


def test_an_output_only_an_element_holds_is_warned_of_per_state_not_at_the_output() -> None:
    """peg_downward's element holds psi in the state that runs it; the other states
    leaving psi out get their own warnings. "every state gives 'psi' no constraint" was
    false there (the state running the element holds it)."""
    text = (ROOT / "tasks" / "peg_downward.task").read_text(encoding="utf-8")
    text = text.replace("    move psi to 0 deg\n", "").replace(
        "    hold x y z phi psi theta\n", "    hold x y z phi theta\n")
    warnings = dsl.load_with_warnings(text, str(ROOT / "tasks" / "e.task"), "task")[1]
    assert [w.key_path for w in warnings] == ["states.approach", "states.settle",
                                              "states.rest"]
    assert all("gives 'psi' no constraint" in w.message for w in warnings)


def test_an_output_every_state_and_element_leaves_out_is_one_warning_at_the_output() -> None:
    """peg_downward without psi anywhere, its element included: one warning, at the
    output, naming both kinds of block (not one per state and one at the element)."""
    text = (ROOT / "tasks" / "peg_downward.task").read_text(encoding="utf-8")
    text = text.replace("    move psi to 0 deg\n", "").replace(
        "    hold x y z phi psi theta\n", "    hold x y z phi theta\n").replace(
        "    hold x phi psi\n", "    hold x phi\n")
    [w] = dsl.load_with_warnings(text, str(ROOT / "tasks" / "e.task"), "task")[1]
    assert w.key_path == "outputs.psi"
    assert w.message.startswith("every state and element gives 'psi' no constraint")
    assert w.hint.endswith(" in each state and element, or remove the output")


def test_the_usual_slips_of_writing_free_say_how_it_is_written() -> None:
    """'free psi, phi' (a comma starts another statement in .task) and YAML 'free: psi'
    (a name, not a list): each error's hint shows the form."""
    [d] = _errors(FREE.replace("    free psi\n", "    free psi, y\n"))
    assert d.message.startswith("unknown keyword 'y' in state 'search'")
    assert d.hint.startswith("a comma starts another statement")
    yaml_text = dsl.write_yaml(dsl.load_text(FREE, "t.task", "task"))
    [d] = _errors(yaml_text.replace("free: [psi]", "free: psi"), "yaml")
    assert d.message == "free is a list of outputs, got 'psi'" and d.hint == "write free: [psi]"


def _refused_within_bound(text: str, syntax: str) -> tuple[list[Diagnostic], str]:
    """The diagnostics of ``text`` refused, and their rendering, found and rendered within
    a bound far above what they take (a hostile file must not hold the reader for long)."""
    start = time.perf_counter()
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, f"t.{syntax}", syntax)
    rendered = str(e.value)
    assert time.perf_counter() - start < 5.0
    return e.value.diagnostics, rendered


@pytest.mark.parametrize("syntax", ["task", "yaml"])
def test_a_free_list_of_5000_unknown_names_is_eleven_errors_in_linear_time(syntax: str) -> None:
    """5,000 names that are no output on one 34 KB line: the first ten each at its name,
    one more at the eleventh counting the rest, all found and rendered in well under the
    bound (it took 29 s: each error's excerpt cleaned the whole line)."""
    names = [f"a{i}" for i in range(5000)]
    text = FREE.replace("    free psi\n", f"    free psi {' '.join(names)}\n")
    if syntax == "yaml":
        text = dsl.write_yaml(dsl.load_text(FREE, "t.task", "task")).replace(
            "free: [psi]", f"free: [psi, {', '.join(names)}]")
    diags, rendered = _refused_within_bound(text, syntax)
    assert [d.key_path for d in diags] == [f"states.search.free[{i}]" for i in range(1, 12)]
    assert diags[0].message == ("unknown output 'a0'; outputs are x, y, z, phi, theta, psi")
    assert diags[-1].message == (
        "4,990 more names in the free list of state 'search' are no output: "
        + ", ".join(f"'a{i}'" for i in range(10, 30))
        + " and 4,970 more; outputs are x, y, z, phi, theta, psi")
    last = diags[-1]
    assert last.pos is not None and last.source_line[last.pos.col - 1:].startswith("a10")
    assert len(rendered) < 10_000


def _unknown_held(text: str, syntax: str, state: str, n: int = 5000) -> str:
    """``text`` with ``n`` names that are no output held in ``state`` (one with 'hold x'):
    on its hold line in .task, as as many 'aN: hold' keys in YAML."""
    names = [f"a{i}" for i in range(n)]
    if syntax == "task":
        at = text.index("    hold x ", text.index(f"state {state}")) + len("    hold x")
        return text[:at] + " " + " ".join(names) + text[at:]
    yaml_text = dsl.write_yaml(dsl.load_text(text, "t.task", "task"))
    at = yaml_text.index("      x: hold\n", yaml_text.index(f"  {state}:\n"))
    return yaml_text[:at] + "".join(f"      {n}: hold\n" for n in names) + yaml_text[at:]


@pytest.mark.parametrize("syntax", ["task", "yaml"])
def test_5000_held_names_that_are_no_output_are_eleven_errors(syntax: str) -> None:
    """'hold x a0 ... a4999' (YAML: 5,000 'aN: hold' constraints) was 5,000 errors; now, as
    in a free list (dsl.name_suggestions.unknown_in_list), the first ten at their names,
    then one at the eleventh counting the rest."""
    text = _unknown_held(BASE, syntax, "search")
    diags, rendered = _refused_within_bound(text, syntax)
    assert [d.key_path for d in diags] == [f"states.search.constraints.a{i}"
                                           for i in range(11)]
    assert diags[0].message == ("unknown output 'a0'; outputs are x, y, z, phi, theta, psi")
    assert diags[-1].message == (
        "4,990 more names in the constraints of state 'search' are no output: "
        + ", ".join(f"'a{i}'" for i in range(10, 30))
        + " and 4,970 more; outputs are x, y, z, phi, theta, psi")
    assert diags[-1].hint == "constraints are on the outputs the task declares"
    last = diags[-1]  # at the name in .task, at its constraint in YAML (as any constraint)
    assert last.pos is not None
    assert (last.source_line[last.pos.col - 1:] if syntax == "task"
            else last.source_line.lstrip()).startswith("a10")
    assert len(rendered) < 10_000


@pytest.mark.parametrize("syntax", ["task", "yaml"])
def test_ten_held_names_that_are_no_output_are_ten_errors(syntax: str) -> None:
    """At the cap, every unknown name has its own error and none counts a rest."""
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(_unknown_held(BASE, syntax, "search", 10), f"t.{syntax}", syntax)
    assert [d.message.split(";")[0] for d in e.value.diagnostics] == [
        f"unknown output 'a{i}'" for i in range(10)]
