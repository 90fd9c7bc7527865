"""The ``estimators`` section: both syntaxes, the writers, the builder, the checks, the schema.

Each test states one claim: the two syntaxes and the builder build one model; the writers
write what the readers read back; bad estimators are positioned errors in both syntaxes.
"""

from __future__ import annotations

from pathlib import Path

import jsonschema
import pytest
import yaml

import dsl
from dsl.errors import TaskFileError
from dsl.estimator_checks import estimator_diagnostics
from dsl.estimators import Estimator
from snapfit.api import kalman, mm, mm_s
from tests.solver.chains import twisted_chain

ROOT = Path(__file__).resolve().parents[2]
YAML = (ROOT / "tasks" / "estop_button.yaml").read_text(encoding="utf-8")
TASK = (ROOT / "tasks" / "estop_button.task").read_text(encoding="utf-8")
LINE = ("estimator grasp on z_u: process_noise 0.001 mm, measurement_noise 2 mm/s, "
        "initial 0 mm, initial_std 3 mm, in estimate_grasp")


def test_shipped_estimator_is_read_alike_from_both_syntaxes() -> None:
    """The e-stop task's estimator, from YAML and from .task, is one model value."""
    a = dsl.load_text(YAML, "e.yaml")
    b = dsl.load_text(TASK, "e.task", syntax="task")
    assert a.estimators == b.estimators == {"grasp": Estimator(
        coordinate="z_u", process_noise_m=1e-6, measurement_noise_m_s=0.002, initial_m=0.0,
        initial_std_m=0.003, states=("estimate_grasp",))}


@pytest.mark.parametrize("syntax", ["yaml", "task"])
def test_writers_round_trip_the_estimator(syntax: str) -> None:
    """write_yaml / write_task, read back: the same task, estimator included."""
    task = dsl.load_text(YAML, "e.yaml")
    text = dsl.write_yaml(task) if syntax == "yaml" else dsl.write_task(task)
    assert dsl.load_text(text, f"w.{syntax}", syntax=syntax) == task
    assert ("estimators:" in text) if syntax == "yaml" else (LINE in text)


def test_a_task_without_estimators_writes_none() -> None:
    """An empty section stays absent: in the JSON, the YAML and the .task text."""
    task = dsl.load_text(YAML, "e.yaml").model_copy(update={"estimators": {}})
    assert "estimators" not in task.to_json_dict()
    assert "estimators" not in dsl.write_yaml(task)
    assert "\nestimator " not in dsl.write_task(task)


def test_builder_kalman_is_the_file_estimator() -> None:
    """kalman(...) builds the very estimator the file declares."""
    est = kalman("z_u", process_noise=0.001 * mm, measurement_noise=2 * mm_s, initial=0 * mm,
                 initial_std=3 * mm, states=["estimate_grasp"])
    assert est == dsl.load_text(YAML, "e.yaml").estimators["grasp"]


def test_schema_validates_the_section_and_refuses_a_bad_key() -> None:
    """The generated schema knows the section: the shipped file passes, a typo does not."""
    schema = dsl.task_schema()
    jsonschema.validate(yaml.safe_load(YAML), schema)
    bad = yaml.safe_load(YAML)
    bad["estimators"]["grasp"]["measurment_noise"] = "2 mm/s"
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(bad, schema)


def _errors(text: str, syntax: str) -> list[str]:
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, f"bad.{syntax}", syntax=syntax)
    return [f"{d.pos.line if d.pos else 0}: {d.message}" for d in e.value.diagnostics]


@pytest.mark.parametrize(("yaml_edit", "task_edit", "says"), [
    (("coordinate: z_u", "coordinate: z_uu"), ("on z_u:", "on z_uu:"),
     "'z_uu' is not an uncertainty coordinate"),
    (("states: [estimate_grasp]", "states: [estimate_grsp]"),
     ("in estimate_grasp", "in estimate_grsp"),
     "unknown state 'estimate_grsp' (did you mean 'estimate_grasp'?); states are "),
    (("states: [estimate_grasp]", "states: [done]"), ("in estimate_grasp", "in done"),
     "'done' is a final state"),
    (("initial_std: 3 mm ", "initial_std: -3 mm "), ("initial_std 3 mm", "initial_std -3 mm"),
     "is out of range; an estimator's initial std is above 0 mm and at most 1000 mm"),
    (("measurement_noise: 2 mm/s", "measurement_noise: 2 mm"),
     ("measurement_noise 2 mm/s", "measurement_noise 2 mm"), "velocity"),
])
def test_bad_estimators_are_positioned_errors_in_both_syntaxes(
        yaml_edit: tuple[str, str], task_edit: tuple[str, str], says: str) -> None:
    """The same mistake is one error at the estimator's line, whichever syntax."""
    for text, (old, new), syntax in ((YAML, yaml_edit, "yaml"), (TASK, task_edit, "task")):
        assert old in text
        bad = text.replace(old, new)
        line = next(i + 1 for i, ln in enumerate(bad.splitlines()) if new.strip() in ln)
        errors = _errors(bad, syntax)
        assert any(says in e and e.startswith(f"{line}:") for e in errors), errors


@pytest.mark.parametrize("syntax", ["task", "yaml"])
def test_5000_states_an_estimator_runs_in_that_are_none_are_eleven_errors_at_the_names(
        syntax: str) -> None:
    """'in estimate_grasp s0 ... s4999' was 5,000 errors, every one at the start of the
    list; now, as every list of names (dsl.name_suggestions.unknown_in_list), the first ten
    each at its name, then one at the eleventh counting the rest."""
    names = [f"s{i}" for i in range(5000)]
    if syntax == "task":
        bad = TASK.replace(LINE, f"{LINE} {' '.join(names)}")
    else:
        bad = YAML.replace("states: [estimate_grasp]",
                           f"states: [estimate_grasp, {', '.join(names)}]")
    assert bad != {"task": TASK, "yaml": YAML}[syntax]
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(bad, f"bad.{syntax}", syntax=syntax)
    diags = e.value.diagnostics
    assert [d.key_path for d in diags] == [f"estimators.grasp.states[{i}]"
                                           for i in range(1, 12)]
    assert diags[0].message.startswith("unknown state 's0'; states are approach, ")
    assert diags[-1].message.startswith(
        "4,990 more names in the states of estimator 'grasp' are no state: 's10', ")
    assert diags[-1].hint == "an estimator runs in states the machine stays in"
    for d, word in ((diags[0], "s0"), (diags[-1], "s10")):
        assert d.pos is not None and d.source_line[d.pos.col - 1:].startswith(word)


@pytest.mark.parametrize(("syntax", "old", "new"), [
    ("yaml", "translate: {z: -z_u}", "translate: {z: -z_v}"),
    ("task", "translate z=-z_u", "translate z=-z_v"),
])
def test_a_typo_in_the_chain_is_pointed_at_the_chain(syntax: str, old: str, new: str) -> None:
    """``z_v`` for ``z_u`` in the chain leaves the estimator on a coordinate no chain has:
    the error stays at the estimator (that is where the names disagree), but its hint says
    the chain's coordinate has no distribution and is likely the typo; and without the
    estimator, the chain's warning is at the coordinate's transform with a did-you-mean."""
    text = {"yaml": YAML, "task": TASK}[syntax]
    assert old in text
    bad = text.replace(old, new)
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(bad, f"bad.{syntax}", syntax=syntax)
    [d] = e.value.diagnostics
    assert d.hint == ("'z_u' is a scene uncertainty, but chain 'switch' names its uncertainty "
                      "coordinate 'z_v', which the scene does not declare: if that is a typo "
                      "of 'z_u', mend it in the chain")
    no_estimator = bad  # the same file without its estimator
    if syntax == "yaml":
        no_estimator = no_estimator[:no_estimator.index("\nestimators:")] + "\n"
    else:
        no_estimator = no_estimator.replace(LINE + "\n", "")
    _, warnings = dsl.load_with_warnings(no_estimator, f"bad.{syntax}", syntax)
    [w] = [w for w in warnings if "z_v" in w.message]
    assert w.key_path == "chains.switch.f2_o2[1]" and w.hint == "did you mean 'z_u'?"
    assert w.pos is not None and new.split()[-1] in no_estimator.splitlines()[w.pos.line - 1]


def test_a_state_written_below_the_estimators_block_is_named_a_state() -> None:
    """The shipped YAML ends with its estimators block; a state appended after it (as the
    tutorial adds its states) was 30 errors of unknown estimator keys: now one error, at
    the entry, that says it is a state and where states go."""
    extra = ('  y_search:\n    description: Slide.\n    constraints:\n      x: hold\n'
             '    until:\n      - "Fy > 3 N -> done"\n')
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(YAML + extra, "e.yaml")
    [d] = e.value.diagnostics
    assert d.message == ("'y_search' has the keys of a state (description, constraints, "
                         "until), not of an estimator: a state goes under 'states:'")
    assert d.key_path == "estimators.y_search"


def test_task_line_needs_its_quantities() -> None:
    """A .task estimator without measurement_noise says what to write."""
    bad = TASK.replace(" measurement_noise 2 mm/s,", "")
    assert any("missing 'measurement_noise'" in e for e in _errors(bad, "task"))


def test_checks_refuse_a_rotating_link_and_a_second_estimator() -> None:
    """The measurement needs f2_o2 without rotation; one estimator per coordinate."""
    task = dsl.load_text(YAML, "e.yaml")
    est = task.estimators["grasp"]
    twisted = task.model_copy(update={
        "chains": {"switch": twisted_chain()},
        "estimators": {"g": est.model_copy(update={"coordinate": "u1"})}})
    assert any("rotates" in d.message for d in estimator_diagnostics(twisted))
    two = task.model_copy(update={"estimators": {"a": est, "b": est}})
    assert any("estimated by 'a' already" in d.message for d in estimator_diagnostics(two))
    assert estimator_diagnostics(task) == []


def test_language_reference_snippets_are_the_shipped_estimator() -> None:
    """docs/language.md's two Estimators blocks read to the shipped task's estimator."""
    text = (ROOT / "docs" / "language.md").read_text(encoding="utf-8")
    section = text.split("## Estimators\n", 1)[1].split("\n## ", 1)[0]
    yaml_block = section.split("```yaml\n", 1)[1].split("```", 1)[0]
    task_block = section.split("```task\n", 1)[1].split("```", 1)[0]
    shipped = dsl.load_text(YAML, "e.yaml")
    no_est = dsl.write_yaml(shipped.model_copy(update={"estimators": {}}))
    from_yaml = dsl.load_text(no_est + "\n" + yaml_block, "doc.yaml")
    no_est_task = dsl.write_task(shipped.model_copy(update={"estimators": {}}))
    from_task = dsl.load_text(no_est_task + "\n" + task_block, "doc.task", syntax="task")
    assert from_yaml.estimators == from_task.estimators == shipped.estimators
