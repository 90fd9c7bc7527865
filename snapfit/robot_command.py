"""``assembly-run robot FILE``: what snapfit sees in an arm file and what it will do with it.

Joints (type, limits, armature), their actuators and the drive snapfit uses (the file's
position servos, or its own impedance), each joint's gain against the physics step,
candidate flange bodies, the effective mass at the flange along the tool axis, and the home
pose it would use in the e-stop scene (by inverse kinematics, as a task without ``home``
gets it).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import mujoco
import numpy as np

from dsl.load import SYNTAX_SUFFIXES
from sim import ArmFile
from sim.arm import flange_candidates, has_hinge, load_problem, no_hinge, prepare_arm
from sim.arm_drive import (
    IMPEDANCE_DAMPING_RATIO,
    IMPEDANCE_FLANGE_STIFFNESS_N_M,
    actuation_of,
    bandwidth_hz,
    gain_reports,
    impedance_gains,
    joint_inertias,
    stability_problems,
)
from sim.arm_ik import UnreachableError, solve_home, start_pose
from sim.effective_mass import effective_mass_kg
from sim.errors import RobotModelError
from sim.estop_scene import ESTOP_HOME_Q_BY_SLOT
from sim.physics import TIMESTEP_S
from snapfit.errors import EXIT_OK, UsageError
from snapfit.robot_file import builtin_flange_pose
from snapfit.subcommand import add_command

_JNT = mujoco.mjtObj.mjOBJ_JOINT


def add_parser(sub: argparse._SubParsersAction) -> None:
    r = add_command(sub, "robot", cmd_robot,
                    "inspect an arm file (MJCF or URDF) as snapfit will drive it")
    r.add_argument("file", help="the arm file (.xml MJCF or .urdf)")
    r.add_argument("--flange", default=None,
                   help="the flange site or body (default: the first candidate body)")
    r.add_argument("--slot", type=int, default=3, help="the e-stop slot of the home (1-5)")


def cmd_robot(args: argparse.Namespace) -> int:
    """Print an arm file's joints and limits, its actuators and what snapfit does with
    them (position servos as they are; torque motors or bare joints by its joint-space
    impedance), each joint's gain against the 1 ms physics step, candidate flange
    bodies, the effective mass at the flange along its z axis, and the home pose a task
    without robot.home gets in the e-stop scene (by IK)."""
    path = Path(args.file).absolute()
    if not path.is_file():
        raise UsageError(f"{args.file}: no such file")
    if args.slot not in ESTOP_HOME_Q_BY_SLOT:
        raise UsageError(f"--slot must be 1 to 5, got {args.slot}")
    if any(path.suffix.lower() in s for s in SYNTAX_SUFFIXES.values()):
        raise UsageError(f"{args.file}: a task file, not an arm file: `robot` reads an "
                         f"arm's MJCF (.xml) or URDF file (`assembly-run explain "
                         f"{args.file}` shows a task's robot)")
    try:
        raw = mujoco.MjSpec.from_file(str(path)).compile()
    except ValueError as e:
        raise UsageError(f"{args.file}: the arm file does not load: {load_problem(e)}") from None
    if not has_hinge(raw):
        raise UsageError(no_hinge(args.file))
    candidates = flange_candidates(raw)
    flange = args.flange or (candidates[0] if candidates else None)
    if flange is None:
        raise UsageError(f"{args.file}: no body below a hinge joint; name one with --flange")
    try:
        arm = prepare_arm(ArmFile(path, (), flange))
    except RobotModelError as e:
        raise UsageError(str(e)) from None
    model = arm.spec.compile()
    data = mujoco.MjData(model)
    print(f"{path}: {model.njnt} joints, {model.nu} actuators, {model.nbody - 1} bodies")
    print(f"candidate flange bodies: {', '.join(candidates) or '(none)'}; using '{flange}'")
    print(f"driven joints, base to flange ({len(arm.joints)}):")
    j_ids = [mujoco.mj_name2id(model, _JNT, j) for j in arm.joints]
    for j in j_ids:
        act = actuation_of(model, j)
        lo, hi = np.degrees(model.jnt_range[j]) if model.jnt_limited[j] else (-math.inf,
                                                                              math.inf)
        what = {"servo": f"position servo kp {act.kp:g} N m/rad: used as it is",
                "motor": f"torque motor (limit {act.torque_limit_nm:g} N m): snapfit's "
                         "impedance",
                "none": "no actuator: snapfit's impedance"}[act.kind]
        print(f"  {mujoco.mj_id2name(model, _JNT, j)}: range {lo:.1f} to {hi:.1f} deg, "
              f"armature {model.dof_armature[model.jnt_dofadr[j]]:g} kg m^2; {what}")
    print(f"F/T sensor site: {arm.ft_site}; flange site: {arm.flange_site}")
    target = builtin_flange_pose(ESTOP_HOME_Q_BY_SLOT[args.slot])
    data.qpos[:] = start_pose(model)
    try:
        home = solve_home(model, arm.joints, arm.flange_site, *target)
        data.qpos[[model.jnt_qposadr[j] for j in j_ids]] = home
        angles = ", ".join(f"{math.degrees(q):.1f}" for q in home)
        print(f"home (e-stop slot {args.slot}, by IK): {angles} deg")
    except UnreachableError as e:
        # No home, no figures at it: the arm's mass and gains at a pose it cannot take
        # would be numbers of nothing (an unreachable pose gave 1e26 kg).
        print(f"home: {e}; the figures at home (effective mass, drive gains) are left out")
        return EXIT_OK
    mujoco.mj_forward(model, data)
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, arm.flange_site)
    mass = effective_mass_kg(model, data, site, data.site_xmat[site].reshape(3, 3)[:, 2])
    print(f"effective mass at the flange along its z axis (at home, no tool): {mass:.2f} kg")
    w2 = 0.0
    if arm.drive == "impedance":
        f = bandwidth_hz(mass)
        w2, _ = impedance_gains(f)
        print(f"drive: joint-space impedance at the physics rate, tau = M (w^2 e + 2 zeta w "
              f"de) + qfrc_bias; bandwidth {f:.1f} Hz (flange stiffness "
              f"{IMPEDANCE_FLANGE_STIFFNESS_N_M:g} N/m over {mass:.2f} kg; the run takes "
              f"the mass with the tool), damping ratio {IMPEDANCE_DAMPING_RATIO:g}")
    else:
        print("drive: the file's position servos")
    vadr = np.array([model.jnt_dofadr[j] for j in j_ids], dtype=np.intp)
    reports = gain_reports(list(arm.joints), arm.drive,
                           [actuation_of(model, j).kp for j in j_ids],
                           joint_inertias(model, data, vadr), TIMESTEP_S, w2)
    print(f"gains at home against the {TIMESTEP_S * 1e3:g} ms step (w dt <= 1):")
    for r in reports:
        print(f"  {r.joint}: kp {r.kp:.4g} N m/rad on {r.inertia:.3g} kg m^2, "
              f"w dt {r.omega_dt:.3f}")
    for problem in stability_problems(reports, TIMESTEP_S):
        print(f"  unstable: {problem}")
    return EXIT_OK


__all__ = ["add_parser", "cmd_robot"]
