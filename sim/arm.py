"""An arm for a scene: the built-in arm's MJCF text or an MJCF or URDF file named by path.

:func:`prepare_arm` loads the robot into a ``mujoco.MjSpec`` that a scene then extends (the
robot's spec is the parent, so its compiler settings, defaults and mesh paths, relative to
its own file, stay as written). It checks what the simulated robot needs and says which
element is missing:

- each named joint is a hinge or slide joint; with no joints named, the hinge joints from
  the base to the flange, in order. Either every joint has a position servo with gear 1
  (``MujocoRobot`` writes joint references) or none has: torque motors and joints without
  an actuator are driven by snapfit's own impedance (:mod:`sim.arm_drive`);
- the flange names a site, or a body (its frame is the flange: a site is added there);
- the F/T site, when named, sits on the flange site's body or on a body welded to it (no
  joint in between), so a tool mounted there moves with the flange and hangs below the
  sensor. When none is named, a massless body welded at the flange carries a new F/T site
  (a force sensor measures between a site's body and its parent: the tool hangs below it);
- ``<force>`` and ``<torque>`` sensors at the F/T site; missing ones are added.

Everything added goes into the in-memory ``MjSpec``; the user's file is only read.

It then gives every colliding robot geom ``contype=1 conaffinity=0``: robot geoms never
collide with each other, only with scene geoms whose ``conaffinity`` has bit 0. Their
friction, ``solref``, ``solimp`` and margin stay as the file sets them.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import NDArray

from dsl.name_suggestions import did_you_mean, listing
from sim.arm_drive import DriveKind, actuation_of, drive_kind
from sim.errors import RobotModelError
from sim.ur5e import UR5E_FLANGE_SITE, UR5E_FT_SITE, UR5E_JOINT_NAMES, ur5e_mjcf

FloatArray = NDArray[np.float64]

ARM_COLLISION_BITS = (1, 0)
"""``contype``, ``conaffinity`` of every colliding robot geom (bit 0: the robot)."""

BUILTIN_ARM_LABEL = "the built-in arm"

ADDED_FLANGE_SITE = "snapfit_flange"
"""The site added at a flange given as a body."""
ADDED_FT_BODY = "snapfit_ft_mount"
ADDED_FT_SITE = "snapfit_ft_sensor"
"""The massless body welded at the flange and its F/T site, added when no F/T site is named."""


@dataclass(frozen=True)
class ArmFile:
    """The description of an arm kept in an MJCF file: where, and which of its elements the
    scene and the simulated robot use (not a robot itself: :class:`sim.robot.MujocoRobot`
    drives the arm once a scene is built around it).

    ``path``: the file (made absolute; MJCF or URDF). ``joints``: the driven joints, base to
    flange (empty: the hinge joints from the base to the flange). ``flange_site``: the
    flange frame, z out of the flange (the tool axis): a site's or a body's name.
    ``ft_site``: the wrist force/torque sensor's site, on the flange's body or a body
    welded to it (None: one is added at the flange).
    """

    path: Path
    joints: tuple[str, ...]
    flange_site: str
    ft_site: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "path", Path(self.path).absolute())
        object.__setattr__(self, "joints", tuple(self.joints))


@dataclass
class PreparedArm:
    """A checked robot spec, ready for a scene.

    ``spec``: the robot's ``MjSpec`` (sensors added, collision bits set). ``mount_body``: the
    F/T site's body, where the tool goes. ``mount_pos`` [m], ``mount_quat``: the flange
    site's pose in that body. ``label``: the file name, for messages. ``joints``,
    ``flange_site``, ``ft_site``: the names the simulated robot uses (the file's, or those
    added). ``drive``: how the joints are driven (:mod:`sim.arm_drive`).
    """

    spec: mujoco.MjSpec
    mount_body: mujoco.MjsBody
    mount_pos: FloatArray
    mount_quat: FloatArray
    label: str
    joints: tuple[str, ...] = ()
    flange_site: str = ""
    ft_site: str = ""
    drive: DriveKind = "servo"


def prepare_arm(robot: ArmFile | None) -> PreparedArm:
    """Load and check ``robot`` (``None``: the built-in UR5e-class arm).

    Raises :class:`RobotModelError` naming the element and attribute at fault.
    """
    ft: str | None
    if robot is None:
        spec = mujoco.MjSpec.from_string(ur5e_mjcf())
        label = BUILTIN_ARM_LABEL
        joints, flange, ft = UR5E_JOINT_NAMES, UR5E_FLANGE_SITE, UR5E_FT_SITE
    else:
        label = str(robot.path)
        joints, flange, ft = robot.joints, robot.flange_site, robot.ft_site
        if not robot.path.is_file():
            raise RobotModelError(f"no MJCF file at {label}", "mjcf")
        try:
            spec = mujoco.MjSpec.from_file(str(robot.path))
        except ValueError as e:
            raise RobotModelError(f"{label}: the arm file does not load: {load_problem(e)}",
                                  "mjcf") from e
    try:
        model = spec.compile()
    except ValueError as e:
        raise RobotModelError(f"{label}: the robot MJCF does not compile: {e}", "mjcf") from e
    if not has_hinge(model):
        raise RobotModelError(no_hinge(label), "mjcf")  # before its flange: no arm at all
    flange_id = _flange(model, flange, label)
    given_flange = flange
    if flange_id < 0:  # a body: its frame is the flange
        body = spec.body(flange)
        body.add_site(name=ADDED_FLANGE_SITE)
        flange = ADDED_FLANGE_SITE
        model = _recompile(spec, label)
        flange_id = mujoco.mj_name2id(model, _SITE, flange)
    if not joints:
        joints = _chain_joints(model, int(model.site_bodyid[flange_id]))
        if not joints:
            raise RobotModelError(
                f"{label}: no hinge joint between the base and the flange '{given_flange}', "
                "so the arm cannot move it; name a site or body at the arm's end "
                f"(candidate bodies: {listing(flange_candidates(model))}), or the joints "
                f"(joints are {_names(model, _JNT)})", "joints")
    for name in joints:
        _check_joint(model, name, label)
    chain = _chain_joints(model, int(model.site_bodyid[flange_id]))
    undriven = [j for j in chain if j and j not in joints]
    if undriven:
        # A hinge between the base and the flange that nothing drives swings freely: the
        # flange goes where gravity and contact take it, and the task times out.
        raise RobotModelError(
            f"{label}: {', '.join(undriven)} {'is a hinge' if len(undriven) == 1 else 'are hinges'}"
            f" between the base and the flange '{given_flange}' and not in the robot's joints, "
            f"so nothing would drive {'it' if len(undriven) == 1 else 'them'}; list every hinge "
            f"from the base to the flange (they are {', '.join(chain)}), or leave out the "
            f"joints line", "joints")
    kinds = [actuation_of(model, mujoco.mj_name2id(model, _JNT, j)) for j in joints]
    drive = drive_kind(kinds)
    if drive is None:
        servos = [j for j, k in zip(joints, kinds, strict=True) if k.kind == "servo"]
        raise RobotModelError(
            f"{label}: joints {', '.join(servos)} have position servos and the others do "
            "not; give every joint a <position> servo or none (snapfit then drives them "
            "all by its impedance)", "joints")
    if ft is None:
        ft = _add_ft_mount(spec, model, flange_id)
        model = _recompile(spec, label)
    ft_id = _site(model, ft, label, "ft_site")
    mount = int(model.site_bodyid[ft_id])
    _check_welded(model, mount, int(model.site_bodyid[flange_id]), flange, ft, label)
    mount_pos, mount_quat = _site_pose_in_body(model, flange_id, mount)
    mount_body = spec.site(ft).parent
    _add_missing_sensors(spec, model, ft, ft_id)
    for geom in spec.geoms:
        if geom.contype or geom.conaffinity:
            geom.contype, geom.conaffinity = ARM_COLLISION_BITS
    return PreparedArm(spec, mount_body, mount_pos, mount_quat, label, tuple(joints), flange,
                       ft, drive)


def load_problem(e: ValueError) -> str:
    """MuJoCo's reason a file does not load, with what it reads: MuJoCo picks a reader by
    the suffix and says only 'could not find decoder' for any other (an .sdf, a .txt)."""
    text = str(e)
    if "could not find decoder" in text:
        return (f"{text}; an arm file is MJCF (.xml) or URDF (.urdf), which MuJoCo reads by "
                f"that suffix")
    return text


def no_hinge(label: str) -> str:
    """The refusal of a file with no hinge joint: ``robot`` and a task say it alike."""
    return (f"{label}: no hinge joint: snapfit drives an arm by its hinge joints, base to "
            "flange, and this file has none (not an arm?)")


def _recompile(spec: mujoco.MjSpec, label: str) -> mujoco.MjModel:
    try:
        return spec.compile()
    except ValueError as e:
        raise RobotModelError(f"{label}: the robot does not compile with the flange and F/T "
                              f"sites added: {e}", "mjcf") from e


def _flange(model: mujoco.MjModel, name: str, label: str) -> int:
    """The flange site's id; -1 when ``name`` is a body (the caller adds a site)."""
    s = mujoco.mj_name2id(model, _SITE, name)
    if s >= 0:
        return int(s)
    body = mujoco.mj_name2id(model, _BODY, name)
    if body > 0:
        return -1
    sites, bodies = _names(model, _SITE), _names(model, _BODY, skip_world=True)
    if body == 0:  # MuJoCo's world body, in every file's list of bodies
        raise RobotModelError(
            f"{label}: '{name}' is the world body, fixed in space (no joint of the arm moves "
            "it), so it cannot be the flange; name a site or body at the arm's end: "
            f"candidate bodies are {listing(flange_candidates(model))}; sites are {sites}",
            "flange_site")
    names = [*_name_list(model, _SITE), *_name_list(model, _BODY, skip_world=True)]
    raise RobotModelError(
        f"{label}: no site or body named '{name}'{did_you_mean(name, names)}; sites are "
        f"{sites}; bodies are {bodies}", "flange_site")


def flange_candidates(model: mujoco.MjModel) -> list[str]:
    """Bodies at the end of a chain of hinge joints: leaves, and bodies below the last
    joint with no joint of their own (where a flange usually is)."""
    has_child = set(int(p) for p in model.body_parentid[1:])
    out = []
    for b in range(1, model.nbody):
        if b not in has_child and _chain_joints(model, b):
            out.append(_body_name(model, b))
    return out


def _chain_joints(model: mujoco.MjModel, body: int) -> tuple[str, ...]:
    """The hinge joints from the base to ``body``, base first (a gripper's are not on it)."""
    names: list[str] = []
    while body > 0:
        adr = int(model.body_jntadr[body])
        for j in reversed(range(adr, adr + int(model.body_jntnum[body]))):
            if int(model.jnt_type[j]) == int(mujoco.mjtJoint.mjJNT_HINGE):
                names.append(mujoco.mj_id2name(model, _JNT, j) or "")
        body = int(model.body_parentid[body])
    return tuple(reversed(names))


def _add_ft_mount(spec: mujoco.MjSpec, model: mujoco.MjModel, flange_id: int) -> str:
    """A massless body welded at the flange site's pose, with an F/T site at its origin."""
    parent_name = _body_name(model, int(model.site_bodyid[flange_id]))
    parent = spec.body(parent_name) if parent_name != "world" else spec.worldbody
    mount = parent.add_body(name=ADDED_FT_BODY, pos=model.site_pos[flange_id],
                            quat=model.site_quat[flange_id])
    mount.add_site(name=ADDED_FT_SITE)
    # URDF import fuses static bodies into their parents: this one must stay a body.
    spec.compiler.fusestatic = False
    return ADDED_FT_SITE


_JNT = mujoco.mjtObj.mjOBJ_JOINT
_SITE = mujoco.mjtObj.mjOBJ_SITE
_BODY = mujoco.mjtObj.mjOBJ_BODY
_ACT = mujoco.mjtObj.mjOBJ_ACTUATOR
_SENSOR = mujoco.mjtObj.mjOBJ_SENSOR
_COUNT = {_JNT: "njnt", _SITE: "nsite", _BODY: "nbody", _ACT: "nu", _SENSOR: "nsensor"}


def _name_list(model: mujoco.MjModel, kind: mujoco.mjtObj,
               skip_world: bool = False) -> list[str]:
    """The named elements of ``kind``, in file order (``skip_world``: without body 0, the
    world, which no file declares and no role can take)."""
    first = 1 if skip_world else 0
    names = [mujoco.mj_id2name(model, kind, i)
             for i in range(first, getattr(model, _COUNT[kind]))]
    return [n for n in names if n]


def _names(model: mujoco.MjModel, kind: mujoco.mjtObj, skip_world: bool = False) -> str:
    """:func:`_name_list` as a message lists it: ``"a, b"``, or ``"(none)"``."""
    return ", ".join(_name_list(model, kind, skip_world)) or "(none)"


def has_hinge(model: mujoco.MjModel) -> bool:
    """Whether ``model`` has a hinge joint: what ``robot`` and a task's arm file need."""
    return any(model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE for j in range(model.njnt))


def _body_name(model: mujoco.MjModel, body: int) -> str:
    return mujoco.mj_id2name(model, _BODY, body) or f"#{body} (unnamed)"


def _check_joint(model: mujoco.MjModel, name: str, label: str) -> None:
    j = mujoco.mj_name2id(model, _JNT, name)
    if j < 0:
        raise RobotModelError(
            f"{label}: no <joint name=\"{name}\">"
            f"{did_you_mean(name, _name_list(model, _JNT))}; joints are "
            f"{_names(model, _JNT)}", "joints")
    kind = int(model.jnt_type[j])
    if kind not in (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)):
        raise RobotModelError(
            f"{label}: <joint name=\"{name}\"> is a {mujoco.mjtJoint(kind).name[6:].lower()} "
            "joint; the robot drives hinge or slide joints", "joints")
    act = actuation_of(model, j)
    if act.problem is not None:
        a = act.actuator
        aname = mujoco.mj_id2name(model, _ACT, a) or f"#{a}"
        raise RobotModelError(
            f"{label}: <actuator name=\"{aname}\"> on joint '{name}' {act.problem}; the robot "
            f"writes joint references into a position servo (<position joint=\"{name}\" "
            "kp=\"...\"/>, gear 1) or drives a torque motor (<motor>) or a bare joint by its "
            "own impedance", "joints")


def _site(model: mujoco.MjModel, name: str, label: str, field: str) -> int:
    s = mujoco.mj_name2id(model, _SITE, name)
    if s < 0:
        own = [n for n in _name_list(model, _SITE)
               if n not in (ADDED_FLANGE_SITE, ADDED_FT_SITE)]
        without = (" (or leave out the ft_sensor line: snapfit then adds the sensor's site "
                   "at the flange)") if field == "ft_site" else ""
        raise RobotModelError(
            f"{label}: no <site name=\"{name}\">{did_you_mean(name, own)}; the file's sites "
            f"are {', '.join(own) or '(none)'}{without}", field)
    return int(s)


def _rigid_root(model: mujoco.MjModel, body: int) -> int:
    """The nearest ancestor-or-self with a joint (0 if welded to the world)."""
    while body > 0 and model.body_jntnum[body] == 0:
        body = int(model.body_parentid[body])
    return body


def _check_welded(
    model: mujoco.MjModel, mount: int, flange_body: int, flange: str, ft: str, label: str
) -> None:
    if _rigid_root(model, mount) != _rigid_root(model, flange_body):
        raise RobotModelError(
            f"{label}: <site name=\"{ft}\"> is on body '{_body_name(model, mount)}', which "
            f"moves relative to <site name=\"{flange}\"> (body "
            f"'{_body_name(model, flange_body)}'); the F/T site must be on the flange's body "
            "or on a body welded to it", "ft_site")


def _pose_in_root(model: mujoco.MjModel, body: int, root: int) -> tuple[FloatArray, FloatArray]:
    """Pose of ``body`` in ``root``, an ancestor-or-self, from the model's body poses."""
    pos, quat = np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0])
    while body != root:
        new_pos, new_quat = np.zeros(3), np.zeros(4)
        mujoco.mju_mulPose(new_pos, new_quat, model.body_pos[body], model.body_quat[body],
                           pos, quat)
        pos, quat = new_pos, new_quat
        body = int(model.body_parentid[body])
    return pos, quat


def _site_pose_in_body(
    model: mujoco.MjModel, site: int, body: int
) -> tuple[FloatArray, FloatArray]:
    """The pose of ``site`` in ``body`` (the two welded), composed from the model's local
    poses: exact when the site sits on that body or at a child body's origin."""
    root = _rigid_root(model, body)
    body_pos, body_quat = _pose_in_root(model, body, root)
    parent_pos, parent_quat = _pose_in_root(model, int(model.site_bodyid[site]), root)
    site_pos, site_quat = np.zeros(3), np.zeros(4)
    mujoco.mju_mulPose(site_pos, site_quat, parent_pos, parent_quat,
                       model.site_pos[site], model.site_quat[site])
    inv_pos, inv_quat = np.zeros(3), np.zeros(4)
    mujoco.mju_negPose(inv_pos, inv_quat, body_pos, body_quat)
    out_pos, out_quat = np.zeros(3), np.zeros(4)
    mujoco.mju_mulPose(out_pos, out_quat, inv_pos, inv_quat, site_pos, site_quat)
    return out_pos, out_quat


def _add_missing_sensors(spec: mujoco.MjSpec, model: mujoco.MjModel, ft: str, ft_id: int) -> None:
    taken = {mujoco.mj_id2name(model, _SENSOR, s) for s in range(model.nsensor)}
    for kind, suffix in ((mujoco.mjtSensor.mjSENS_FORCE, "force"),
                         (mujoco.mjtSensor.mjSENS_TORQUE, "torque")):
        present = any(
            int(model.sensor_type[s]) == int(kind)
            and int(model.sensor_objtype[s]) == int(_SITE)
            and model.sensor_objid[s] == ft_id
            for s in range(model.nsensor)
        )
        if not present:
            name = f"{ft}_{suffix}"
            spec.add_sensor(name="" if name in taken else name, type=kind,
                            objtype=_SITE, objname=ft)
