"""The impact-speed cap (runtime.impact): F = v sqrt(m k) held under the task's limits,
computed once at a state's entry from the robot's effective mass and contact stiffness."""

from __future__ import annotations

import math

import numpy as np
import pytest

from runtime.executor import run
from runtime.impact import cap_plan
from runtime.run_result import Status
from solver.compile import compile_task
from tests.runtime.fake_robot import FakeRobot
from tests.runtime.tasks import probe_task

SLOT = (np.array([0.5, 0.0, 0.1]), np.eye(3))
Q0 = np.array([0.51, 0.005, 0.1 + 0.15 + 0.05, 0.0, 0.0, np.pi])


class _CountingRobot(FakeRobot):
    """A fake robot that records every effective-mass query (the direction asked)."""

    def __init__(self, *args: object, **kwargs: object) -> None:
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]
        self.asked: list[np.ndarray] = []

    def effective_mass_kg(self, direction: np.ndarray) -> float:
        self.asked.append(np.array(direction))
        return super().effective_mass_kg(direction)


def _run(mass_kg: float):  # type: ignore[no-untyped-def]
    compiled = compile_task(probe_task(), {"slot": SLOT})
    robot = _CountingRobot(Q0, floor_z_m=0.1, mass_kg=mass_kg)
    return compiled, run(compiled, robot), robot


def test_the_plan_caps_the_guarded_move_and_the_force_loop_only() -> None:
    """down moves z until Fz > 3 N (a guarded move); press holds 10 N on z (a force loop);
    approach's position moves and every hold are left alone."""
    compiled = compile_task(probe_task(), {"slot": SLOT})
    plan = dict(zip((s.name for s in compiled.states), cap_plan(compiled), strict=True))
    z = compiled.output_names.index("z")
    assert plan["down"] == ((z, "move"),)
    assert plan["press"] == ((z, "force"),)
    assert plan["approach"] == ()


def test_a_light_arm_keeps_its_declared_speed() -> None:
    """4 kg on the fake's 2e4 N/m floor: 20 mm/s predicts 5.7 N, under 60 N: no cap."""
    _, result, _ = _run(4.0)
    assert result.status is Status.SUCCEEDED
    assert result.speed_caps == ()
    assert "speed_caps" not in result.summary()


def test_a_heavy_arm_meets_the_floor_at_the_capped_speed() -> None:
    """1000 kg: 20 mm/s would hit with 89 N; the cap is 60 / sqrt(1000 * 2e4) = 13.4 mm/s,
    and the trace shows z moving at that speed in 'down'. The press's 5 mm/s stays."""
    compiled, result, _ = _run(1000.0)
    assert result.status is Status.SUCCEEDED
    (cap,) = result.speed_caps
    want = 60.0 / math.sqrt(1000.0 * 2e4)
    assert (cap.state, cap.output, cap.kind) == ("down", "z", "move")
    assert cap.declared_m_s == pytest.approx(0.02)
    assert cap.capped_m_s == pytest.approx(want, rel=1e-3)
    assert "13.4 mm/s" in cap.text() and "60 N" in cap.text()
    assert result.summary()["speed_caps"][0]["state"] == "down"
    down = result.trace.column("state") == compiled.state_index("down")
    z = result.trace.group("y")[down, compiled.output_names.index("z")]
    t = result.trace.column("time_s")[down]
    speed = -np.polyfit(t[10:-10], z[10:-10], 1)[0]
    assert speed == pytest.approx(want, rel=0.02)


def test_the_mass_is_asked_once_per_entry_along_the_motion() -> None:
    """Nothing per tick: one query per capped output per state entry (down, press), each
    along z, the direction that output moves the flange (the tick's own probe)."""
    _, _, robot = _run(4.0)
    assert len(robot.asked) == 2
    for u in robot.asked:
        assert abs(abs(u[2]) - 1.0) < 1e-6
