"""DivergenceCheck: a non-finite state anywhere, or MuJoCo's instability warning."""

from __future__ import annotations

import math

import mujoco
import pytest

from sim import SimDivergedError
from sim.divergence import DivergenceCheck
from tests.sim.arm_in_scene import arm_in_scene


@pytest.mark.parametrize(("field", "value"), [("qacc", math.nan), ("qacc", math.inf),
                                              ("qpos", math.nan), ("qpos", -math.inf)])
def test_a_non_finite_entry_anywhere_is_divergence(field: str, value: float) -> None:
    """Any dof, not just the arm's, and even where the other vector is 0 (0 * inf is nan)."""
    robot = arm_in_scene()[0]
    robot.step()
    d = robot._sim.data
    check = DivergenceCheck(d)
    assert not check.diverged()
    getattr(d, "qpos" if field == "qacc" else "qacc")[-1] = 0.0
    getattr(d, field)[-1] = value  # the last dof: a hook joint, not the arm
    assert check.diverged()


@pytest.mark.parametrize("warning", [mujoco.mjtWarning.mjWARN_BADQPOS,
                                     mujoco.mjtWarning.mjWARN_BADQVEL,
                                     mujoco.mjtWarning.mjWARN_BADQACC])
def test_a_mujoco_instability_warning_is_divergence(warning: mujoco.mjtWarning) -> None:
    """The counters are read through a live view: a warning after the check was made counts."""
    robot = arm_in_scene()[0]
    d = robot._sim.data
    check = DivergenceCheck(d)
    assert not check.diverged()
    d.warning[int(warning)].number = 1
    assert check.diverged()


def test_the_robot_raises_and_stays_diverged() -> None:
    robot = arm_in_scene()[0]
    robot._sim.data.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)].number = 1
    with pytest.raises(SimDivergedError, match="instability warning"):
        robot.step()
    assert robot.diverged
    with pytest.raises(SimDivergedError, match="after divergence"):
        robot.step()
