"""A chattering arm stops with a named safety stop instead of running on (issue 10).

The built-in arm's wrist_3 servo is made far too stiff (kp 1e5 N m/rad, no armature) after
the episode's reset, so it gets past the stability check done there, as a gain the check
cannot see would. Without the watch this run rang at 250 Hz through approach and the
searches and ended 1.75 s later on a 496 N raw-force stop at the first contact."""

from __future__ import annotations

from pathlib import Path

import mujoco

import dsl
from runtime.run_result import Status
from snapfit.episode import build_episode
from snapfit.runner import compile_for_scene, run_episode

ROOT = Path(__file__).resolve().parents[2]


def test_a_too_stiff_wrist_is_stopped_for_chatter_and_named() -> None:
    compiled = compile_for_scene(dsl.load(ROOT / "tasks" / "estop_button.task"))
    ep = build_episode(compiled.task, 0)
    m = ep.sim.model
    act = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, "wrist_3")
    m.actuator_gainprm[act, 0] = 1e5
    m.actuator_biasprm[act, 1] = -1e5
    m.dof_armature[m.jnt_dofadr[m.actuator_trnid[act, 0]]] = 0.0
    result = run_episode(compiled, 0, episode=ep).result
    assert result.status is Status.ABORTED
    assert result.abort is not None and result.abort.limit == "chatter"
    assert "joint 'wrist_3' chatters" in result.abort.detail
    assert result.cycle_time_s < 0.1  # within a few windows, not at the first contact
    assert result.summary()["abort"]["detail"] == result.abort.detail
