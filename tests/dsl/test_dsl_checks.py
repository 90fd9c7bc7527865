"""dsl.checks: static checks that the bad-input corpus does not already pin."""

from __future__ import annotations

from pathlib import Path

import pytest

import dsl
from dsl import model as m
from dsl.errors import Diagnostic, TaskFileError

MINIMAL = (Path(__file__).parent / "data" / "minimal.yaml").read_text()


def _edit(*pairs: tuple[str, str]) -> str:
    text = MINIMAL
    for old, new in pairs:
        assert old in text, old
        text = text.replace(old, new)
    return text


def _warnings(text: str) -> list[str]:
    return [d.message for d in dsl.load_with_warnings(text, "t.yaml")[1]]


def _errors(text: str) -> list[str]:
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, "t.yaml")
    return [d.message for d in e.value.diagnostics]


def test_the_minimal_task_is_clean() -> None:
    """The base of the corpus loads with no error and no warning."""
    assert _warnings(MINIMAL) == []


def test_theta_setpoint_near_90_deg_warns() -> None:
    """A theta position setpoint within 15 deg of 90 deg warns of the ZYX singularity."""
    theta = ("free: [x, y, phi, theta]    #", "free: [x, y, phi, psi]    #")
    text = _edit(("      psi: {position: 10 deg}", "      theta: {position: 80 deg}"), theta)
    assert _warnings(text) == [
        "the setpoint of 'theta' in state 'approach' is 80 deg, within 15 deg of 90 deg, "
        "where the ZYX angles are singular"]
    far = _edit(("      psi: {position: 10 deg}", "      theta: {position: 70 deg}"), theta)
    assert _warnings(far) == []


def test_effort_quantities_follow_the_output_kind() -> None:
    """On an angle output, force is N m, stiffness N m/rad and gains deg/s/(N m)."""
    phi = ("    free: [x, y, phi, theta]\n", "    free: [x, y, theta]\n")  # search's
    ok = _edit(("      psi: hold\n", "      psi: {force: 1 N m, gain: 20 deg/s/(N m)}\n"
                "      phi: {compliant: {stiffness: 2 N m/rad}}\n"), phi)
    assert _warnings(ok) == []
    bad = _edit(("      psi: hold\n", "      psi: {force: 1 N, gain: 0.5 mm/s/N}\n"
                 "      phi: {compliant: {stiffness: 2 N/m}}\n"), phi)
    assert _errors(bad) == [
        "the force setpoint of 'psi' must be a torque [N m], got a force [N] ('N')",
        "the gain of 'psi' must be a torque gain [deg/s/(N m)], got a force gain [mm/s/N] "
        "('mm/s/N')",
        "the stiffness of 'phi' must be a rotational stiffness [N m/deg], got a stiffness "
        "[N/m] ('N/m')"]


def test_a_torque_setpoint_above_max_torque_warns() -> None:
    """Force limits are checked for moments too, against max_torque."""
    text = _edit(("      psi: hold\n", "      psi: {force: 6 N m}\n"))
    assert _warnings(text) == [
        "the force setpoint of 'psi' in state 'search' is 6 N m, above robot.limits.torque "
        "5 N m: the run would stop there"]


def test_error_of_a_hold_output_is_allowed() -> None:
    """error(out) is defined wherever out is under position or hold control."""
    text = _edit(('"Fz > 4 N -> done"', '"Fz > 4 N and abs(error(psi)) < 1 deg -> done"'))
    assert _warnings(text) == []


def test_final_states_are_not_states_and_initial_is_not_final() -> None:
    """A final state has no constraints; the machine cannot start in one."""
    text = _edit(("initial: approach", "initial: done"),
                 ("states:\n", "states:\n  failed:\n    constraints: {}\n"
                  "    timeout: 1 s -> done\n"))
    assert _errors(text) == [
        "the initial state 'done' is a final state",
        "final state 'failed' is also defined in states; a final state has no constraints "
        "and no exits"]


def test_an_undeclared_uncertainty_coordinate_warns() -> None:
    """An uncertainty coordinate without a distribution is taken as 0: a warning."""
    text = _edit(("    z_u: {uniform: [-5 mm, 5 mm]}", "    box_x: {uniform: [-5 mm, 5 mm]}"))
    assert _warnings(text) == [
        "uncertainty coordinate 'z_u' has no distribution in scene.uncertainties; it is taken "
        "as 0"]


def test_output_expressions_use_feature_coordinates_of_one_chain_only() -> None:
    """An output mixing dimensions or calling a function is an error."""
    text = _edit(("outputs: [x, y, z, phi, theta, psi]",
                  'outputs: [x, y, z, phi, theta, psi, {a: "x + phi"}, {b: "abs(x)"}]'))
    assert _errors(text) == [
        "'x + phi' adds an angle [deg] to a length [mm]",
        "an output is built from feature coordinates, numbers and + - * /; 'abs(x)' is not "
        "allowed there"]


def test_home_has_one_angle_per_joint() -> None:
    """A home posture must give every joint an angle."""
    text = _edit(("  period: 1 ms", "  period: 1 ms\n  home: [0 deg, 0 deg]"))
    assert _errors(text) == ["home gives 2 joint angles for 6 joints"]


def test_check_of_a_task_built_in_code() -> None:
    """check() returns the warnings of a built task and raises on its errors."""
    task = dsl.load_text(MINIMAL, "t.yaml")
    assert dsl.check(task) == []
    search = task.states["search"]
    broken = task.model_copy(update={"states": {
        **task.states,
        "search": search.model_copy(update={"timeout": m.Timeout(after_s=1.0, target="nowhere")}),
    }})
    with pytest.raises(TaskFileError) as e:
        dsl.check(broken)
    assert e.value.diagnostics == [Diagnostic(
        "unknown state 'nowhere'; states are approach, search, done, failed",
        key_path="states.search.timeout")]


def test_one_unknown_state_named_by_many_exits_is_one_error() -> None:
    """The shipped task without 'failed' under final: one error, at its first use, whose
    hint counts the other exits (they were 20 identical errors); another unknown name is
    still an error of its own."""
    text = (Path(__file__).parents[2] / "tasks" / "estop_button.yaml").read_text()
    assert text.count("  failed: failure\n") == 1
    text = text.replace("  failed: failure\n", "").replace("-> reseat", "-> reseet")
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(text, str(Path(__file__).parents[2] / "tasks" / "t.yaml"))
    unknown = [d for d in e.value.diagnostics if d.message.startswith("unknown state")]
    assert [d.message.split(";")[0] for d in unknown] == [
        "unknown state 'failed'", "unknown state 'reseet' (did you mean 'reseat'?)"]
    assert unknown[0].pos is not None and unknown[0].pos.line == 100
    assert unknown[0].hint.startswith("20 other exits name 'failed' too (not repeated)")
    assert unknown[1].hint == ""


def test_the_singularity_hint_names_the_output_on_the_middle_angle() -> None:
    """peg_downward's chain is rotate_zyx phi psi theta: psi is the middle angle. Its
    warning's hint said "keep theta in position control", theta being held there."""
    path = Path(__file__).resolve().parents[2] / "tasks" / "peg_downward.task"
    text = path.read_text(encoding="utf-8").replace(
        "    hold x y z phi psi theta\n    until time_in_state > 0.2 s -> downward\n",
        "    hold x y z phi theta\n    force psi 0.1 N m\n"
        "    until time_in_state > 0.2 s -> downward\n")
    [w] = dsl.load_with_warnings(text, str(path), "task")[1]
    assert w.message.startswith("'psi' is under force control in state 'settle'")
    assert w.hint.startswith("ZYX angles are singular where the middle angle of rotate_zyx "
                             "('psi' here) is +-90 deg; keep 'psi' in position control")
