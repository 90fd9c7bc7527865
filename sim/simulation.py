"""The MuJoCo model and data of one episode, shared by the robot and the ground truth."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from sim.errors import SimError

_STATE_SIG = mujoco.mjtState.mjSTATE_INTEGRATION
"""The physics state a snapshot holds: MuJoCo's integration state (time, qpos, qvel, act,
warm start, ctrl and the other inputs), all a run needs to go on bit for bit."""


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

    def physics_state(self) -> list[Any]:
        """The physics state now (``_STATE_SIG``) as JSON data, for a snapshot."""
        state = np.zeros(mujoco.mj_stateSize(self.model, _STATE_SIG))
        mujoco.mj_getState(self.model, self.data, state, _STATE_SIG)
        return list(state.tolist())

    def restore_physics_state(self, values: Any) -> None:
        """Set the physics state from :meth:`physics_state` of a simulation of the same
        model; :class:`SimError` when the number of values is not this model's."""
        physics = np.asarray(values, dtype=float)
        size = mujoco.mj_stateSize(self.model, _STATE_SIG)
        if physics.shape != (size,):
            raise SimError(f"snapshot has {physics.size} physics values; this model needs {size}")
        mujoco.mj_setState(self.model, self.data, physics, _STATE_SIG)
