"""End to end with the robot named by MJCF path: the e-stop task runs on an arm from a file.

The file is the built-in arm's own MJCF, so the run must succeed as with ``model: ur5e``;
what is tested is the path from the task file (``robot.mjcf`` relative to the task's folder,
``robot.home`` required) through the scene built around that file.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import dsl
from dsl.errors import TaskFileError
from runtime.executor import Status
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


def test_an_mjcf_robot_without_home_is_a_task_file_error(tmp_path: Path) -> None:
    """The built-in home angles are for the built-in arm: an MJCF robot must give its own."""
    task = dsl.load(_task_with_mjcf_robot(tmp_path, home=False))
    with pytest.raises(TaskFileError) as info:
        compile_for_scene(task)
    text = str(info.value)
    assert "robot.home is required for an MJCF robot" in text
    assert "built-in home angles are for the built-in arm only" in text
