"""One simulated episode of a task: sampled truth, the MuJoCo robot, the ground truth probe.

This is the one place that joins the task model (``dsl``) with the simulator (``sim``): it
maps a task's scene name to a built-in scene (``estop_box``: :mod:`sim.estop_scene`;
``peg_in_hole``: :mod:`sim.peg_scene`), checks that the task's scene parameters and
uncertainties are ones that scene knows, samples the
uncertainties from the seed, builds the scene with that truth, and hands the runtime only the
``Robot``. The :class:`sim.SimTruth` probe stays here, for the summary's ``sim_truth``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, TypeGuard

import mujoco
import numpy as np

from dsl.errors import Diagnostic, TaskFileError
from dsl.fields import PHYSICS_STEP_S
from dsl.model import Task
from dsl.name_suggestions import did_you_mean
from dsl.units import (
    ANGLE,
    ANGULAR_STIFFNESS,
    DIMENSIONLESS,
    LENGTH,
    TIME,
    dims_noun,
    format_quantity,
)
from sim import (
    ESTOP_CONTACT_STIFFNESS_N_M,
    ESTOP_HOME_Q_BY_SLOT,
    ESTOP_TOOL_BODY,
    N_SLOTS,
    PEG_HOME_Q,
    PEG_TOOL_BODY,
    EstopSceneParams,
    FtSensorParams,
    MujocoSim,
    PegSceneParams,
    PegTruth,
    RobotModelError,
    SimDivergedError,
    SimError,
    SimTruth,
    SnapClock,
    TruthRecordingRobot,
    build_estop_model,
    build_peg_model,
    check_dimensions,
    nominal_frames,
    peg_nominal_frames,
    sample_uncertainties,
)
from sim.errors import UnstableGainError
from snapfit.robot_file import (
    ROBOT_KEYS,
    ArmNames,
    arm_file_of,
    arm_names,
    resolve_robot,
    robot_path,
)

# Uncertainties the e-stop scene can vary: task name -> (EstopSceneParams field, dimension).
ESTOP_UNCERTAINTIES = {
    "box_x": ("box_dx_m", LENGTH),
    "box_y": ("box_dy_m", LENGTH),
    "box_yaw": ("box_yaw_rad", ANGLE),
    "z_u": ("z_u_m", LENGTH),
    # Scene physics, varied per seed like the poses: the sliding friction coefficient of
    # the scene's contacts and the latch (hook) spring.
    "friction": ("friction", DIMENSIONLESS),
    "latch_stiffness": ("hook_stiffness_nm_rad", ANGULAR_STIFFNESS),
}
# Uncertainties that must stay positive whatever is drawn: only bounded distributions.
_POSITIVE = ("friction", "latch_stiffness")
ESTOP_PARAMS = {"slot": int, "friction": float}
# The peg-in-hole scene: task name -> (PegSceneParams field, dimension) / (field, scale to SI).
PEG_UNCERTAINTIES = {
    "part_y": ("part_dy_m", LENGTH),
    "part_z": ("part_dz_m", LENGTH),
    "part_theta": ("part_theta_rad", ANGLE),
}
PEG_PARAMS = {"peg_diameter_mm": ("peg_diameter_m", 1e-3), "clearance_mm": ("clearance_m", 1e-3),
              "depth_mm": ("depth_m", 1e-3), "chamfer_mm": ("chamfer_m", 1e-3),
              "friction": ("friction", 1.0)}
SCENES = ("estop_box", "peg_in_hole")
_SCENE_PARAMS: dict[str, Any] = {"estop_box": ESTOP_PARAMS, "peg_in_hole": PEG_PARAMS}
_SCENE_UNCERTAINTIES: dict[str, Any] = {"estop_box": ESTOP_UNCERTAINTIES,
                                        "peg_in_hole": PEG_UNCERTAINTIES}
BUILTIN_ROBOTS = ("ur5e",)
# RobotModelError.field -> the task file's key.
_ROBOT_KEYS = ROBOT_KEYS


def _not_in_scene(scene: str, kind: str, key: str, known: list[str], lead: str) -> str:
    """``scene 'estop_box' has no parameter 'slott' (did you mean 'slot'?); parameters are
    slot, friction``: an unknown key of a scene, with the near name and the valid ones."""
    return (f"scene '{scene}' has no {kind} '{key}'{did_you_mean(key, known)}; {lead} "
            f"{', '.join(known)}")


def _is_number(value: object) -> TypeGuard[int | float]:
    """An int or a float (a bool never reaches here: the readers and SceneSpec refuse it)."""
    return isinstance(value, int | float)


def _shown(value: object) -> str:
    """A refused scene value as the user wrote it, its kind said where the text hides it."""
    if isinstance(value, str):
        try:
            float(value)
        except ValueError:
            return f"the name {value!r}"
        return f"the text {value!r} (a number is written without quotes)"
    return str(value)


def scene_diagnostics(task: Task, file: str = "") -> list[Diagnostic]:
    """What the built-in scenes reject in a task: unknown scene, parameter, uncertainty or
    robot model; an MJCF robot file that is missing or comes without ``robot.home``."""
    out: list[Diagnostic] = []
    sc = task.scene
    if sc.name not in SCENES:
        out.append(Diagnostic(f"unknown scene '{sc.name}'{did_you_mean(sc.name, SCENES)}; "
                              f"scenes are {', '.join(SCENES)}", sc.pos, "scene.name"))
        return out
    known_params, known_unc = _SCENE_PARAMS[sc.name], _SCENE_UNCERTAINTIES[sc.name]
    for key, value in sc.params.items():
        if key not in known_params:
            out.append(Diagnostic(_not_in_scene(sc.name, "parameter", key, list(known_params),
                                                "parameters are"),
                                  sc.pos, f"scene.params.{key}"))
        elif key == "slot" and not (_is_number(value) and isinstance(value, int)
                                    and 1 <= value <= N_SLOTS):
            out.append(Diagnostic(f"slot must be a whole number from 1 to {N_SLOTS}, got "
                                  f"{_shown(value)}", sc.pos, "scene.params.slot"))
        elif key == "friction" and not (_is_number(value) and 0 < value < math.inf):
            out.append(Diagnostic(f"friction is a positive number (the sliding friction "
                                  f"coefficient), got {_shown(value)}", sc.pos,
                                  "scene.params.friction"))
        elif sc.name == "peg_in_hole" and not _is_number(value):
            out.append(Diagnostic(f"scene parameter '{key}' must be a number, got "
                                  f"{_shown(value)}", sc.pos, f"scene.params.{key}"))
    if sc.name == "peg_in_hole" and not out:
        try:
            check_dimensions(peg_params_of(task))
        except SimError as e:
            out.append(Diagnostic(str(e), sc.pos, "scene.params"))
    for key, dist in sc.uncertainties.items():
        if key not in known_unc:
            out.append(Diagnostic(_not_in_scene(sc.name, "uncertainty", key, list(known_unc),
                                                "it varies"),
                                  dist.pos, f"scene.uncertainties.{key}"))
        elif dist.dims != known_unc[key][1]:
            want = dims_noun(known_unc[key][1])
            out.append(Diagnostic(f"uncertainty '{key}' must be {want}", dist.pos,
                                  f"scene.uncertainties.{key}"))
        elif not all(math.isfinite(v) for v in dist.params_si) or (
                dist.kind == "uniform" and not math.isfinite(dist.params_si[1]
                                                             - dist.params_si[0])):
            # The sampler (numpy) refuses such a range, and the scene cannot hold the value.
            out.append(Diagnostic(f"uncertainty '{key}': the scene samples only finite values "
                                  f"from a finite range, got {dist.kind}"
                                  f"{tuple(dist.params_si)} (SI)", dist.pos,
                                  f"scene.uncertainties.{key}"))
        elif key in _POSITIVE and (dist.kind == "normal" or min(dist.params_si) <= 0):
            out.append(Diagnostic(
                f"uncertainty '{key}' must stay positive: give uniform(lo, hi) with lo > 0 "
                "or a fixed positive value (a normal distribution can draw any value)",
                dist.pos, f"scene.uncertainties.{key}"))
        elif key == "friction" and "friction" in sc.params:
            out.append(Diagnostic("friction is given both as a scene parameter and as an "
                                  "uncertainty; keep one", dist.pos,
                                  "scene.uncertainties.friction"))
    if not out:
        out.extend(_frame_diagnostics(task))
    rb = task.robot
    if rb.mjcf is not None:
        path = robot_mjcf_path(task)
        if not path.is_file():
            out.append(Diagnostic(f"no MJCF file at {path} (a relative robot.mjcf is taken from "
                                  "the task file's folder)", rb.pos, "robot.mjcf"))
    elif rb.model not in BUILTIN_ROBOTS:
        out.append(Diagnostic(
            f"unknown robot model '{rb.model}'{did_you_mean(str(rb.model), BUILTIN_ROBOTS)}; "
            f"robots are {', '.join(BUILTIN_ROBOTS)} "
            "(or name an MJCF file with robot.mjcf)", rb.pos, "robot.model"))
    return out


def _frame_diagnostics(task: Task) -> list[Diagnostic]:
    """Scene frames the scene does not have, at the frame line (the solver would refuse
    them at the chain that uses them)."""
    known = list(scene_frames(task))
    return [Diagnostic(f"scene has no frame '{f.ref}'{did_you_mean(f.ref, known)}; it has "
                       f"{', '.join(known)}", f.pos, f"frames.{name}.scene")
            for name, f in task.frames.items() if f.source == "scene" and f.ref not in known]


def _name_diagnostics(sim: MujocoSim, task: Task, names: ArmNames) -> list[Diagnostic]:
    """The robot's joints, flange and sensor sites the model lacks, at their keys, with
    the nearest name the model has."""
    joint, site = mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_SITE
    wanted = [*((f"robot.joints[{i}]", joint, n) for i, n in enumerate(names.joints)),
              ("robot.flange", site, names.flange_site), ("robot.ft_sensor", site, names.ft_site)]
    out: list[Diagnostic] = []
    for key, kind, name in wanted:
        known = sim.names_of(kind)
        word = "joint" if kind == joint else "site"
        # One joint is enough: a file of made-up joint names would repeat the list six times.
        if name not in known and not (kind == joint and any("joint" in d.message for d in out)):
            out.append(Diagnostic(f"unknown {word} '{name}'{did_you_mean(name, known)}; "
                                  f"{word}s are {', '.join(known)}", task.robot.pos, key))
    return out


robot_mjcf_path = robot_path
_robot_model_of = arm_file_of


def default_home_of(task: Task) -> tuple[float, ...]:
    """The built-in arm's home in the task's scene [rad] (an arm file's home reaches its
    flange pose)."""
    if task.scene.name == "peg_in_hole":
        return PEG_HOME_Q
    return ESTOP_HOME_Q_BY_SLOT[slot_of(task)]


def resolved(task: Task) -> Task:
    """``task`` with an arm file's joints and home filled in (``snapfit.robot_file``)."""
    check_scene(task)
    return resolve_robot(task, default_home_of(task))


def check_scene(task: Task, file: str = "") -> None:
    """Raise :class:`TaskFileError` if the built-in scene cannot run ``task``."""
    diags = scene_diagnostics(task, file)
    if diags:
        raise TaskFileError(diags)


def slot_of(task: Task) -> int:
    return int(task.scene.params.get("slot", 3))


def peg_params_of(task: Task, sampled: dict[str, float] | None = None) -> PegSceneParams:
    """The peg scene's dimensions from the task's parameters, the truth from ``sampled``."""
    fields: dict[str, Any] = {PEG_PARAMS[k][0]: float(v) * PEG_PARAMS[k][1]
                              for k, v in task.scene.params.items()}
    fields.update({PEG_UNCERTAINTIES[k][0]: v for k, v in (sampled or {}).items()})
    return PegSceneParams(**fields)


def scene_frames(task: Task) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """The NOMINAL scene frames the compiler gets (never the sampled truth)."""
    if task.scene.name == "peg_in_hole":
        return peg_nominal_frames()
    return nominal_frames(slot_of(task))


@dataclass
class Episode:
    """A ready episode: the robot for the runtime, the truth probe for the summary."""

    seed: int
    sampled: dict[str, float]
    params: EstopSceneParams | PegSceneParams
    robot: TruthRecordingRobot
    truth: SimTruth | PegTruth
    sim: MujocoSim

    def truth_summary(self) -> dict[str, Any]:
        # The true contact force on the tool over the run, from MuJoCo's contacts (no
        # filter, no noise): the largest net force (what the parts really felt, the wrist
        # sensor's force less inertia and weight) and the largest of one contact point.
        cp = self.robot.contact_peak
        peak = {"peak_contact_force_n": round(cp.peak_n, 3),
                "peak_point_contact_force_n": round(cp.peak_point_n, 3)}
        if isinstance(self.truth, PegTruth):
            return {**self.truth.summary(), **peak}
        assert isinstance(self.params, EstopSceneParams)
        snap = self.truth.snapshot()
        clock = self.robot.snap_clock
        # Latched: the end pose, and a hook that did go over the ridge (sim.truth.SnapClock).
        snapped = snap.snapped and (clock is None or clock.snap_time_s is not None)
        return {**peak,
            "seated": bool(snap.seated),
            "snapped": bool(snapped),
            "goal_reached": bool(snap.seated and snapped),
            "z_u_true_m": round(float(snap.z_u_true_m), 6),
            "box_dx_m": round(self.params.box_dx_m, 6),
            "box_dy_m": round(self.params.box_dy_m, 6),
            "box_yaw_rad": round(self.params.box_yaw_rad, 6),
            "friction": round(self.params.friction, 6),
            "latch_stiffness_nm_rad": round(self.params.hook_stiffness_nm_rad, 6),
            # When the latch snapped (the learned snap detector's training label), or None.
            "snap_time_s": (None if self.robot.snap_clock is None
                            or self.robot.snap_clock.snap_time_s is None
                            else round(self.robot.snap_clock.snap_time_s, 6)),
        }


def _seeds(seed: int) -> tuple[int, int]:
    """Independent seeds for the scene truth and the sensor noise, both from the run seed."""
    a, b = np.random.SeedSequence(seed).generate_state(2)
    return int(a), int(b)


def build_episode(task: Task, seed: int) -> Episode:
    """Sample the task's uncertainties from ``seed`` and build the simulated episode."""
    task = resolved(task)
    truth_seed, noise_seed = _seeds(seed)
    specs = {k: (d.kind, tuple(d.params_si)) for k, d in task.scene.uncertainties.items()}
    sampled = sample_uncertainties(specs, truth_seed)
    params: EstopSceneParams | PegSceneParams
    if task.scene.name == "peg_in_hole":
        params = peg_params_of(task, sampled)
    else:
        fields: dict[str, Any] = {ESTOP_UNCERTAINTIES[k][0]: v for k, v in sampled.items()}
        if "friction" in task.scene.params:
            fields["friction"] = float(task.scene.params["friction"])
        params = EstopSceneParams(slot=slot_of(task), **fields)
    rb = task.robot
    try:
        model = (build_peg_model(params, _robot_model_of(task))
                 if isinstance(params, PegSceneParams)
                 else build_estop_model(params, _robot_model_of(task)))
    except RobotModelError as e:
        # The robot file lacks what the task names: a mistake in the task file (or the robot's).
        raise TaskFileError([Diagnostic(str(e), rb.pos, _ROBOT_KEYS[e.field])]) from e
    sim = MujocoSim.from_model(model)
    ss = task.scene.sensor
    sensor = FtSensorParams(filter_window_s=ss.filter_window_s, noise_force_n=ss.noise_force_n,
                            noise_torque_nm=ss.noise_torque_nm, seed=noise_seed,
                            force_range_n=ss.force_range_n, torque_range_nm=ss.torque_range_nm,
                            force_drift_n_per_s=ss.force_drift_n_per_s,
                            torque_drift_nm_per_s=ss.torque_drift_nm_per_s,
                            sample_period_s=ss.sample_period_s, latency_s=ss.latency_s)
    tool = PEG_TOOL_BODY if isinstance(params, PegSceneParams) else ESTOP_TOOL_BODY
    # The peg scene's contacts are not measured: no impact-speed cap there (docs/impact.md).
    stiffness = math.nan if isinstance(params, PegSceneParams) else ESTOP_CONTACT_STIFFNESS_N_M
    try:
        names = arm_names(task)
        if bad_names := _name_diagnostics(sim, task, names):
            raise TaskFileError(bad_names)  # not a SimError: it passes the except below
        robot = TruthRecordingRobot(sim, names.joints, names.flange_site, names.ft_site,
                                    rb.control_period_s,
                                    sensor, tool_body=tool,
                                    max_joint_speed_rad_s=rb.limits.max_joint_speed_rad_s,
                                    latency_s=rb.latency_s,
                                    contact_stiffness_n_m=stiffness)
    except SimError as e:
        # A joint, site or period the model does not have is a mistake in the task file.
        if "filter_window" in str(e):  # the one refusal of the window: below one step
            raise TaskFileError([Diagnostic(
                f"a filter of {format_quantity(ss.filter_window_s, TIME)} is shorter than "
                f"one physics step ({format_quantity(PHYSICS_STEP_S, TIME)}), the least "
                f"the simulated sensor averages over; give at least "
                f"{format_quantity(PHYSICS_STEP_S, TIME)}", task.scene.sensor.pos,
                "scene.sensor.filter")]) from e
        raise TaskFileError([Diagnostic(str(e), rb.pos, "robot")]) from e
    truth: SimTruth | PegTruth
    if isinstance(params, PegSceneParams):
        default_home, truth = PEG_HOME_Q, PegTruth(sim, params)
    else:
        default_home, truth = ESTOP_HOME_Q_BY_SLOT[params.slot], SimTruth(sim)
        robot.snap_clock = SnapClock(sim, rb.control_period_s)
    home = rb.home_q_rad if rb.home_q_rad is not None else default_home
    try:
        robot.reset(home)  # the arm settles at home and the sensor is tared: physics runs
    except UnstableGainError as e:
        raise TaskFileError([Diagnostic(f"the arm's joint gains cannot be integrated at the "
                                        f"physics step: {e}", rb.pos, "robot")]) from e
    except SimDivergedError:
        raise  # the physics failed: the simulator's failure (exit 3), not a mistake of the file
    except SimError as e:
        if rb.home_q_rad is not None:
            # A home the task gives (the wrong number of angles, the tool in contact there).
            raise TaskFileError([Diagnostic(str(e), rb.pos, "robot.home")]) from e
        # Before any control: the scene the file samples cannot even stand still with the
        # arm at its home (a box moved by 1e305 m).
        drawn = ", ".join(f"{k} = {v:.6g}" for k, v in sorted(sampled.items()))
        raise TaskFileError([Diagnostic(
            f"the scene cannot settle with the robot at home before the run ({e}); "
            f"sampled uncertainties (SI): {drawn or 'none'}", task.scene.pos, "scene")]) from e
    return Episode(seed=seed, sampled=sampled, params=params, robot=robot, truth=truth, sim=sim)
