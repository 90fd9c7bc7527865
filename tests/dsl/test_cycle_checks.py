"""dsl.cycle_checks: an unbounded cycle is named as a real way round the graph and shown
at the exit that closes it, in both syntaxes (a component's own order is not a path)."""

from __future__ import annotations

import dsl

HEAD = """task base
robot:
    joints shoulder_pan shoulder_lift elbow wrist_1 wrist_2 wrist_3
    flange flange; ft_sensor ft_sensor; period 1 ms
    limits force 60 N, torque 5 N m, joint_speed 60 deg/s
scene estop_box:
    uncertain z_u uniform(-5 mm, 5 mm)
    sensor filter 10 ms
frame slot = scene slot
frame flange = robot flange
chain switch: slot -> above_slot -> switch_tip -> flange
    o1_f1: translate x y z
    f1_f2: rotate_zyx phi theta psi
    f2_o2: uncertain translate z=-z_u
outputs x y z phi theta psi
defaults position_gain 8 /s, force_gain 0.5 mm/s/N, torque_gain 20 deg/s/(N m)
start a
final done success, failed failure
"""

# a -> b -> a and a -> c -> a: one component {a, b, c} whose Tarjan order (a, b, c) is no
# path (no exit b -> c); the shortest way round from a is a -> b -> a.
STATES = """state a "First.":
    force z 3 N
    until Fz > 2 N -> b
    until Fz > 9 N -> c
    timeout 2 s -> failed
state b "Second.":
    force z 3 N
    until Fz < 1 N -> done
    until time_in_state > 1 s -> a
state c "Third.":
    force z 3 N
    timeout 1 s -> a
"""


def _cycle_warnings(text: str, name: str, syntax: str) -> list[dsl.Diagnostic]:
    _, warnings = dsl.load_with_warnings(text, name, syntax)
    return [w for w in warnings if "cycle" in w.message]


def test_the_warning_names_a_way_round_and_points_at_its_closing_exit() -> None:
    """The ring is a -> b -> a (each arrow an exit of the task), shown at b's 'until ... ->
    a' target, not at a state's header or description."""
    [w] = _cycle_warnings(HEAD + STATES, "cyc.task", "task")
    assert w.message.startswith("the states a -> b -> a form a cycle that nothing bounds")
    assert w.key_path == "states.b.until[1]"
    assert w.pos is not None and (w.pos.line, w.pos.col) == (27, 34)


def test_yaml_shows_it_at_the_same_exit() -> None:
    """The YAML form of the same task: the same ring and key path, at the transition's
    line (not the state's first key, its description)."""
    task, _ = dsl.load_with_warnings(HEAD + STATES, "cyc.task", "task")
    text = dsl.write_yaml(task)
    [w] = _cycle_warnings(text, "cyc.yaml", "yaml")
    assert w.key_path == "states.b.until[1]"
    assert w.pos is not None
    assert "-> a" in text.splitlines()[w.pos.line - 1]


def test_a_timeout_that_closes_a_self_loop_is_shown_at_the_timeout() -> None:
    """A state whose timeout re-enters it: the ring a -> a, at the timeout line."""
    text = HEAD + 'state a "Only.":\n    force z 3 N\n    until Fz > 2 N -> done\n' \
                  "    timeout 1 s -> a\n"
    [w] = _cycle_warnings(text, "self.task", "task")
    assert w.message.startswith("the states a -> a form a cycle")
    assert w.key_path == "states.a.timeout"
    assert w.pos is not None and w.pos.line == 22
