"""dsl.text.writer: any Task -> canonical .task text that reads back into the same Task."""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from dsl import model as m
from dsl.chains import AxisCoord, Translate
from dsl.control_modes import CompliantMode, HoldMode, PositionMode
from dsl.scene_spec import Distribution
from tests.golden import assert_golden

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted((ROOT / "tasks").glob("*.task")) + sorted((ROOT / "tasks").glob("*.yaml"))


@pytest.mark.parametrize("path", SHIPPED, ids=[p.name for p in SHIPPED])
def test_written_text_reads_back_into_the_same_task(path: Path) -> None:
    """load_text(write_task(t), syntax="task") == t for every shipped task, both syntaxes;
    the JSON dump is unchanged too."""
    task = dsl.load(path)
    back = dsl.load_text(dsl.write_task(task), "w.task", syntax="task")
    assert back == task
    assert dsl.to_json(back) == dsl.to_json(task)


@pytest.mark.parametrize("path", SHIPPED, ids=[p.name for p in SHIPPED])
def test_writing_is_canonical(path: Path) -> None:
    """Writing the task read back from written text gives the same text (a fixed point)."""
    text = dsl.write_task(dsl.load(path))
    assert dsl.write_task(dsl.load_text(text, "w.task", syntax="task")) == text


def test_the_written_estop_task_is_pinned(request: pytest.FixtureRequest) -> None:
    """The canonical text of the shipped e-stop task, as a person reads it, is pinned."""
    text = dsl.write_task(dsl.load(ROOT / "tasks" / "estop_button.yaml"))
    assert_golden("dsl_task/estop_button.written.task", text, request)


def test_every_construct_of_the_model_survives_the_round_trip() -> None:
    """Constructs the shipped task does not use: mjcf, home, params of each type, normal and
    fixed distributions, relative moves, gains, compliance, expression outputs, damping,
    texts that are not names, an empty link."""
    task = dsl.load(ROOT / "tasks" / "estop_button.yaml")
    robot = task.robot.model_copy(update={"model": None, "mjcf": "arms/my arm.xml",
                                          "home_q_rad": (0.0, -1.5, 1.5, 0.0, 1.2, 0.25)})
    scene = task.scene.model_copy(update={
        "params": {"slot": 3, "scale": 1.5, "mode": "fast", "label": "two words", "k": -2},
        "uncertainties": {**task.scene.uncertainties,
                          "mass": Distribution(kind="normal", params_si=(0.5, 0.01),
                                               dims=(0, 1, 0, 0)),
                          "z_u": Distribution(kind="fixed", params_si=(0.002,),
                                              dims=(1, 0, 0, 0))}})
    chain = task.chains["switch"].model_copy(update={"o1_f1": (
        Translate(axes=(AxisCoord(axis="x", coord="x"), AxisCoord(axis="y", coord="y"),
                        AxisCoord(axis="z", coord="z", sign=-1))),)})
    approach = task.states["approach"]
    constraints = dict(approach.constraints)
    constraints["x"] = PositionMode(setpoint_si=0.002, relative=True, gain_per_s=4.0)
    constraints["y"] = CompliantMode(stiffness_si=500.0, gain_si=0.002)
    constraints["phi"] = HoldMode(gain_per_s=3.0)
    constraints["psi"] = HoldMode(gain_per_s=3.0)
    state = approach.model_copy(update={"constraints": constraints,
                                        "description": 'say "hi" # not a comment'})
    outputs = {**task.outputs, "tilt": m.Output(expr=dsl.parse_expression("theta + psi / 2"))}
    defaults = task.defaults.model_copy(update={"damping": 0.001})
    edited = task.model_copy(update={
        "robot": robot, "scene": scene, "chains": {"switch": chain}, "outputs": outputs,
        "defaults": defaults, "states": {**task.states, "approach": state},
        "description": "", "version": 3})
    text = dsl.write_task(edited)
    back, _ = __import__("dsl.text.front", fromlist=["parse_task"]).parse_task(text, "w.task")
    assert back == edited
