"""docs/tutorial.md's YAML blocks, put together as its reader does, check as the page says:
after 4.5 the only error is the y search section 5 writes (the z searches' new targets and
guard are right), and at the end of 7 the task passes with the warnings the page names,
and without them once the push's and the seat's lines of its last block are in."""

from __future__ import annotations

import re

import pytest

import dsl
from dsl.errors import TaskFileError
from tests.paths import ROOT

DOC = (ROOT / "docs" / "tutorial.md").read_text(encoding="utf-8")


def _blocks(title: str) -> list[str]:
    section = DOC.split(f"\n## {title}\n", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"^```yaml\n(.*?)^```", section, re.M | re.S)


def _head() -> str:
    """Sections 1 to 3: the robot, the scene, the chain and the first state, which now
    leaves for the searches (section 4's first words)."""
    (robot,) = _blocks("1. The robot and the scene")
    (chain,) = _blocks("2. The kinematic chain")
    (first,) = _blocks("3. The first state, and how to run one state at a time")
    return robot + chain + first.replace("-> done", "-> fast_z_search") + "\n"


def _up_to_4_5() -> tuple[str, str]:
    """The states through section 4.5 (its z searches in place of section 4's), and its
    estimator block, which goes after the states."""
    searches, grasp = _blocks("4.5 Estimating the grasp on the box top")
    states, estimators = grasp.split("\nestimators:\n")
    return searches + "\n" + states + "\n", "estimators:\n" + estimators


def _with_params(states: str) -> str:
    """Section 6's rewrite: the contact forces, gains and levelling speeds by name."""
    return (states.replace("{force: 3 N, gain: 1 mm/s/N}",
                           "{force: contact_force, gain: contact_gain}")
            .replace("{velocity: -15 deg/s}", "{velocity: -level_speed}"))


def _at_the_end_of_7(with_its_last_block: bool) -> str:
    states, estimators = _up_to_4_5()
    (search,) = _blocks("5. Searching with the contact force held: y and x")
    rotations, params, _ = _blocks("6. Rotations: into the slot")
    push, rest, change = _blocks("7. Push until the snap, then prove it")
    pushing = push + "\n" + rest
    if with_its_last_block:
        z, psi = (line.split("#")[0].rstrip() for line in change.strip("\n").split("\n"))
        pushing = (pushing.replace("      z: {force: 20 N, gain: 1 mm/s/N}", z)
                   .replace("      psi: {force: 0.1 N m}", psi))
        assert "20 N," not in pushing and "0.1 N m" not in pushing
    return (_head() + states + _with_params(search) + "\n" + _with_params(rotations) + "\n"
            + pushing + "\n" + estimators + "\n" + params)


def test_after_4_5_the_only_error_is_the_y_search_to_come() -> None:
    states, estimators = _up_to_4_5()
    with pytest.raises(TaskFileError) as e:
        dsl.load_text(_head() + states + estimators, "my_estop.yaml", "yaml")
    (d,) = e.value.diagnostics
    assert d.message.startswith("unknown state 'y_search'")
    assert d.key_path == "states.tilt_back.until[0]"
    task, _ = dsl.load_with_warnings(_head() + states + estimators, "my_estop.yaml",
                                     "yaml", pending="y_search")  # as run --until y_search
    searches = [task.states[s] for s in ("fast_z_search", "slow_z_search")]
    assert [t.target for s in searches for t in s.transitions] == [
        "slow_z_search", "level_on_top", "level_on_top"]
    assert [c.to_text() for c in searches[1].fail_if] == ["travel(z) < -25 mm"]


def test_at_the_end_of_7_the_unused_parameters_are_the_only_warnings() -> None:
    _, warnings = dsl.load_with_warnings(_at_the_end_of_7(False), "my_estop.yaml", "yaml")
    assert sorted(w.message for w in warnings) == ["parameter 'lean_torque' is never used",
                                                   "parameter 'push_force' is never used"]


def test_with_the_push_s_and_the_seat_s_parameter_lines_7_checks_clean() -> None:
    task, warnings = dsl.load_with_warnings(_at_the_end_of_7(True), "my_estop.yaml", "yaml")
    assert [w.render() for w in warnings] == []
    text = dsl.write_task(task)  # the names kept, as fmt keeps them
    for name in ("push", "seat"):
        state = text.split(f"\nstate {name} ", 1)[1].split("\n\n", 1)[0]
        assert "    force z push_force gain 1 mm/s/N\n" in state
        assert "    force psi lean_torque\n" in state
