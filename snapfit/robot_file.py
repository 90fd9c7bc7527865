"""A task's robot made concrete: the joints, sites and home an arm file leaves unsaid.

A task may name an arm file with only ``mjcf`` and ``flange`` (issue 10): the joints are
then the arm's hinge joints from the base to the flange, the F/T sensor a site added at the
flange, and the home the joint angles that put the flange where the scene's start pose has
it (:func:`sim.arm_ik.solve_home`, from the file's keyframe or ``qpos0``, within the joint
limits). :func:`resolve_robot` fills those into the task once, before it is compiled (the
solver needs the number of joints), and :func:`arm_names` gives the names the simulated
robot uses in the scene (the added sites have snapfit's names, not the task's).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from dsl.errors import Diagnostic, TaskFileError
from dsl.file_paths import beside_task
from dsl.model import Task
from dsl.robots import UR5E_FT_SITE, UR5E_JOINT_NAMES
from sim import ArmFile
from sim.arm import PreparedArm, prepare_arm
from sim.arm_ik import UnreachableError, solve_home
from sim.errors import RobotModelError
from sim.ur5e import UR5E_FLANGE_SITE, build_ur5e_model

# RobotModelError.field -> the task file's key.
ROBOT_KEYS = {"mjcf": "robot.mjcf", "joints": "robot.joints", "flange_site": "robot.flange",
              "ft_site": "robot.ft_sensor"}


@dataclass(frozen=True)
class ArmNames:
    """The names the simulated robot uses: ``joints``, ``flange_site``, ``ft_site``."""

    joints: tuple[str, ...]
    flange_site: str
    ft_site: str


def robot_path(task: Task) -> Path:
    """The task's ``robot.mjcf`` as a path: relative ones against the task file's folder."""
    assert task.robot.mjcf is not None
    return beside_task(task.robot.mjcf, task.pos.file if task.pos is not None else None)


def arm_file_of(task: Task) -> ArmFile | None:
    """The scene's robot: None for the built-in arm, else the task's arm file."""
    rb = task.robot
    if rb.mjcf is None:
        return None
    return ArmFile(robot_path(task), rb.joints, rb.flange, rb.ft_sensor)


def prepared_arm(task: Task) -> PreparedArm:
    """The task's arm, loaded and checked; a RobotModelError is the task file's mistake."""
    arm = arm_file_of(task)
    try:
        return _prepared(arm, _stamp(arm))
    except RobotModelError as e:
        raise TaskFileError([Diagnostic(str(e), task.robot.pos, ROBOT_KEYS[e.field])]) from e


def _stamp(arm: ArmFile | None) -> float:
    """The file's modification time: an edited file is loaded afresh."""
    return 0.0 if arm is None or not arm.path.is_file() else arm.path.stat().st_mtime


@functools.lru_cache(maxsize=8)
def _prepared(arm: ArmFile | None, stamp: float) -> PreparedArm:
    return prepare_arm(arm)


def arm_names(task: Task) -> ArmNames:
    """The joints and sites of the task's robot as the scene's model has them."""
    if task.robot.mjcf is None:
        rb = task.robot
        return ArmNames(rb.joints or UR5E_JOINT_NAMES, rb.flange, rb.ft_sensor or UR5E_FT_SITE)
    arm = prepared_arm(task)
    return ArmNames(arm.joints, arm.flange_site, arm.ft_site)


def builtin_flange_pose(home_q: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Where the built-in arm's flange is at ``home_q`` [rad]: the scene's start pose
    (position [m], 3x3 rotation, world); both arms stand at the world origin."""
    model = build_ur5e_model()
    data = mujoco.MjData(model)
    data.qpos[: len(home_q)] = home_q
    mujoco.mj_kinematics(model, data)
    s = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, UR5E_FLANGE_SITE)
    return data.site_xpos[s].copy(), data.site_xmat[s].reshape(3, 3).copy()


def resolve_robot(task: Task, default_home: tuple[float, ...]) -> Task:
    """``task`` with its robot's joints and home filled in (a task that gives them, or a
    built-in arm's, comes back as it is). ``default_home``: the built-in arm's home in the
    scene [rad], whose flange pose an arm file's home must reach."""
    rb = task.robot
    update: dict[str, object] = {}
    if not rb.joints:
        update["joints"] = arm_names(task).joints
    if rb.mjcf is not None and rb.home_q_rad is None:
        update["home_q_rad"] = _home_by_ik(task, default_home)
    if not update:
        return task
    return task.model_copy(update={"robot": rb.model_copy(update=update)})


def _home_by_ik(task: Task, default_home: tuple[float, ...]) -> tuple[float, ...]:
    prepared_arm(task)  # the file's own mistakes first, at their keys
    try:
        return _solve(arm_file_of(task), _stamp(arm_file_of(task)), default_home)
    except UnreachableError as e:
        raise TaskFileError([Diagnostic(f"robot.home not given, and {e}",
                                        task.robot.pos, "robot.home")]) from e


@functools.lru_cache(maxsize=16)
def _solve(file: ArmFile | None, stamp: float, default_home: tuple[float, ...]
           ) -> tuple[float, ...]:
    arm = _prepared(file, stamp)
    pos, rot = builtin_flange_pose(default_home)
    return solve_home(arm.spec.compile(), arm.joints, arm.flange_site, pos, rot,
                      "the scene's start pose (the flange above the part, z down)")


def drive_lines(task: Task) -> list[str]:
    """How the arm file's joints are driven, for ``explain``: the drive, the impedance's
    bandwidth and the flange mass it came from, each joint's gain against the physics
    step, and the home (seed 0's episode, arm settled at home with the tool)."""
    from snapfit.episode import build_episode, resolved  # episode imports this module

    given = task.robot.home_q_rad is not None
    task = resolved(task)
    robot = build_episode(task, 0).robot
    lines = ["arm file", f"  joints {' '.join(task.robot.joints)}"]
    assert task.robot.home_q_rad is not None
    home = ", ".join(f"{np.degrees(q):.1f}" for q in task.robot.home_q_rad)
    lines.append(f"  home {home} deg" + ("" if given else " (by IK to the scene's start pose)"))
    if robot.drive == "impedance":
        lines.append(f"  drive: snapfit's joint-space impedance (torque motors or no actuators),"
                     f" {robot.bandwidth_hz:.1f} Hz for {robot.flange_mass_kg:.2f} kg at the "
                     "flange (with the tool), damping ratio 1")
    else:
        lines.append("  drive: the file's position servos, as they are")
    for g in robot.gains:
        lines.append(f"    {g.joint}: kp {g.kp:.4g} N m/rad on {g.inertia:.3g} kg m^2, "
                     f"w dt {g.omega_dt:.3f} (bound kp <= {g.bound:.4g})")
    return lines
