"""The MuJoCo model and data of one episode, shared by the robot and the ground truth."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco

from sim.errors import SimError


@dataclass
class MujocoSim:
    """Holder of one episode's ``MjModel`` and ``MjData``.

    The :class:`~sim.robot.MujocoRobot` advances it; :class:`~sim.truth.SimTruth` reads it.
    Only the simulator's own code gets this object; the runtime sees the robot protocol.
    """

    model: mujoco.MjModel
    data: mujoco.MjData

    @classmethod
    def from_model(cls, model: mujoco.MjModel) -> MujocoSim:
        """A fresh ``MjData`` for ``model``."""
        return cls(model, mujoco.MjData(model))

    def names_of(self, kind: mujoco.mjtObj) -> list[str]:
        """The names of the model's elements of ``kind`` (joints, sites, ...), in id order;
        unnamed ones left out."""
        count = {
            mujoco.mjtObj.mjOBJ_JOINT: self.model.njnt,
            mujoco.mjtObj.mjOBJ_SITE: self.model.nsite,
            mujoco.mjtObj.mjOBJ_BODY: self.model.nbody,
            mujoco.mjtObj.mjOBJ_GEOM: self.model.ngeom,
            mujoco.mjtObj.mjOBJ_SENSOR: self.model.nsensor,
            mujoco.mjtObj.mjOBJ_ACTUATOR: self.model.nu,
        }.get(kind, 0)
        return [n for n in (mujoco.mj_id2name(self.model, kind, i) for i in range(count)) if n]

    def id_of(self, kind: mujoco.mjtObj, name: str) -> int:
        """The id of the named element; :class:`SimError` listing valid names if unknown."""
        index = int(mujoco.mj_name2id(self.model, kind, name))
        if index < 0:
            valid = ", ".join(self.names_of(kind))
            kind_name = str(kind).rsplit("_", 1)[-1].lower()
            raise SimError(f"unknown {kind_name} '{name}'; {kind_name}s are {valid}")
        return index
