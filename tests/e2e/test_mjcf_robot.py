"""End to end with the robot named by MJCF path: the e-stop task runs on an arm from a file.

The file is the built-in arm's own MJCF, so the run must succeed as with ``model: ur5e``;
what is tested is the path from the task file (``robot.mjcf`` relative to the task's folder,
``robot.home`` given, or found by IK) through the scene built around that file.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import dsl
from runtime.run_result import Status
from sim import ESTOP_HOME_Q_BY_SLOT
from sim.ur5e import ur5e_mjcf
from snapfit.runner import compile_for_scene, run_episode
from tests.paths import beside_task_models

ROOT = Path(__file__).resolve().parents[2]
ESTOP = ROOT / "tasks" / "estop_button.yaml"
MODEL_LINE = "  model: ur5e                   # the built-in UR5e-class arm"
PERIOD_LINE = "  period: 1 ms"


def _home_line() -> str:
    angles = ", ".join(f"{math.degrees(q):.9f} deg" for q in ESTOP_HOME_Q_BY_SLOT[3])
    return f"  home: [{angles}]"


def _task_with_mjcf_robot(folder: Path, home: bool = True) -> Path:
    """The e-stop task in ``folder`` with ``mjcf: arm.xml`` (written there) for the model."""
    text = ESTOP.read_text()
    assert MODEL_LINE in text and PERIOD_LINE in text
    text = text.replace(MODEL_LINE, "  mjcf: arm.xml")
    if home:
        text = text.replace(PERIOD_LINE, f"{PERIOD_LINE}\n{_home_line()}", 1)
    (folder / "arm.xml").write_text(ur5e_mjcf())
    path = beside_task_models(folder) / "estop_button.yaml"
    path.write_text(text)
    return path


def test_estop_task_on_an_mjcf_robot_succeeds_seated_and_snapped(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Seed 0 on the arm from arm.xml (found next to the task file, not in the working
    directory) succeeds; the truth says seated and snapped."""
    path = _task_with_mjcf_robot(tmp_path)
    monkeypatch.chdir(ROOT)
    report = run_episode(compile_for_scene(dsl.load(path)), seed=0)
    r = report.result
    assert r.status is Status.SUCCEEDED, r.reason
    assert report.sim_truth["seated"] and report.sim_truth["snapped"]


def test_an_mjcf_robot_without_home_gets_the_start_pose_by_ik(tmp_path: Path) -> None:
    """No robot.home: the compiled task's home comes from IK (issue 10) and puts the
    file's flange where the built-in arm's home puts it."""
    import mujoco
    import numpy as np

    from snapfit.robot_file import builtin_flange_pose

    compiled = compile_for_scene(dsl.load(_task_with_mjcf_robot(tmp_path, home=False)))
    home = compiled.task.robot.home_q_rad
    assert home is not None and len(home) == 6
    model = mujoco.MjModel.from_xml_string(ur5e_mjcf())
    data = mujoco.MjData(model)
    data.qpos[:6] = home
    mujoco.mj_kinematics(model, data)
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "flange")
    pos, rot = builtin_flange_pose(ESTOP_HOME_Q_BY_SLOT[3])
    assert np.linalg.norm(data.site_xpos[site] - pos) < 1e-4
    assert np.allclose(data.site_xmat[site].reshape(3, 3), rot, atol=1e-3)
