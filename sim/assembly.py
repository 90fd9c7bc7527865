"""Put a scene together around a robot: the robot's spec, the scene's parts, the tool.

A scene is written as two small MJCF documents, each with its own compiler settings,
defaults and assets: the *parts* (floor, fixtures, lights: the world) and the *tool*
(whatever the flange carries, one body). :func:`assemble_scene` attaches both to the
robot's ``MjSpec`` (from :func:`sim.arm.prepare_arm`, built-in arm or file alike):
the parts at the world origin, the tool in the F/T site's body at the flange pose, so the
tool's z axis is the flange's. Then it pins the physics options (:mod:`sim.physics`).

Attaching under a prefix keeps the parts' default classes and assets apart from the
robot's (a robot file may well have a class ``arm`` or a mesh ``base``); the bodies, geoms,
joints and sites then get their plain names back, because the scene's code and the task
file address them by those names. A robot element with one of those names is an error.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from sim.arm import ArmFile, PreparedArm
from sim.errors import RobotModelError, SimError
from sim.physics import contact_default_xml, pin_options

FloatArray = NDArray[np.float64]

_PARTS_PREFIX = "scene/"
_TOOL_PREFIX = "tool/"
_NAMED_KINDS = ("bodies", "geoms", "joints", "sites")


@dataclass
class AssembledScene:
    """The scene's spec and which geoms are the scene's own (not the robot's).

    ``scene_geoms``: names of the parts' and the tool's geoms (all are named).
    """

    spec: mujoco.MjSpec
    scene_geoms: tuple[str, ...]


def assemble_scene(arm: PreparedArm, parts_mjcf: str, tool_mjcf: str) -> AssembledScene:
    """Attach the scene's parts and tool to ``arm``'s spec and pin the physics options."""
    parts = _load(parts_mjcf, "parts")
    tool = _load(tool_mjcf, "tool")
    spec = arm.spec
    _check_clashes(spec, (parts, tool), arm.label)
    scene_geoms = tuple(g.name for piece in (parts, tool) for g in piece.geoms)
    spec.attach(parts, frame=spec.worldbody.add_frame(), prefix=_PARTS_PREFIX)
    mount = arm.mount_body.add_frame(pos=arm.mount_pos, quat=arm.mount_quat)
    spec.attach(tool, frame=mount, prefix=_TOOL_PREFIX)
    for kind in _NAMED_KINDS:
        for element in getattr(spec, kind):
            for prefix in (_PARTS_PREFIX, _TOOL_PREFIX):
                if element.name.startswith(prefix):
                    element.name = element.name[len(prefix):]
    pin_options(spec)
    return AssembledScene(spec, scene_geoms)


def _load(text: str, what: str) -> mujoco.MjSpec:
    piece = mujoco.MjSpec.from_string(text)
    unnamed = [kind for kind in ("geoms", "bodies") for e in getattr(piece, kind)
               if not e.name and e is not piece.worldbody]
    if unnamed:
        # The scene looks its geoms up by name (friction, truth), so all are named.
        raise SimError(f"the scene's {what} have unnamed {unnamed[0]}")
    return piece


def _check_clashes(spec: mujoco.MjSpec, pieces: tuple[mujoco.MjSpec, ...], label: str) -> None:
    for kind in _NAMED_KINDS:
        robot_names = {e.name for e in getattr(spec, kind) if e.name} - {"world"}
        scene_names = {e.name for piece in pieces for e in getattr(piece, kind)}
        clash = sorted(robot_names & scene_names)
        if clash:
            element = {"bodies": "body", "geoms": "geom", "joints": "joint", "sites": "site"}[kind]
            raise RobotModelError(
                f"{label}: <{element} name=\"{clash[0]}\"> has the name of one of the scene's "
                f"{kind}; rename it (the scene's {kind} are {', '.join(sorted(scene_names))})",
                "mjcf")


def xyz_text(values: tuple[float, ...] | list[float] | NDArray[np.float64]) -> str:
    """Numbers as an MJCF attribute value (``"0.1 0 0.25"``), to 9 significant digits."""
    return " ".join(f"{float(v):.9g}" for v in values)


def piece_mjcf(name: str, classes: str, assets: str, worldbody: str) -> str:
    """One scene piece (parts or tool) as an MJCF document: the project's contact defaults
    plus the piece's own default ``classes``, its ``assets`` and its ``worldbody``."""
    return f"""<mujoco model="{name}">
<compiler angle="radian" autolimits="true"/>
<default>
{contact_default_xml()}
{classes}
</default>
<asset>
{assets}
</asset>
<worldbody>
{worldbody}
</worldbody>
</mujoco>"""


@dataclass(frozen=True)
class CompiledScene:
    """A scene's nominal model, compiled once, and the ids of the scene's own geoms."""

    model: mujoco.MjModel
    scene_geoms: NDArray[np.intp]


def compile_scene(scene: AssembledScene, robot: ArmFile | None, label: str) -> CompiledScene:
    """Compile an assembled scene; a MuJoCo refusal becomes a :class:`SimError` naming the
    scene (``label``, e.g. "the e-stop scene") and the robot file it was built around."""
    try:
        model = scene.spec.compile()
    except ValueError as e:
        where = "" if robot is None else f" around {robot.path}"
        raise SimError(f"{label}{where} failed to compile: {e}") from e
    ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, g) for g in scene.scene_geoms]
    return CompiledScene(model, np.array(ids, dtype=np.intp))


def file_stamp(robot: ArmFile | None) -> tuple[int, int] | None:
    """The robot file's mtime [ns] and size, to key a cache of compiled scenes (an edit to
    the file is picked up); None for the built-in arm."""
    if robot is None or not robot.path.is_file():
        return None
    st = robot.path.stat()
    return st.st_mtime_ns, st.st_size


def episode_model(base: CompiledScene, body: str, pos_m: FloatArray, quat: FloatArray,
                  friction: float) -> mujoco.MjModel:
    """A fresh copy of a scene's compiled model for one episode: the scene's part ``body`` at
    its true pose (``pos_m`` [m], ``quat`` w x y z, in its parent's frame) and the scene's own
    geoms given the sliding ``friction``. The cached base stays nominal."""
    model = copy.deepcopy(base.model)
    part = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body)
    model.body_pos[part] = pos_m
    model.body_quat[part] = quat
    model.geom_friction[base.scene_geoms, 0] = friction
    return model
