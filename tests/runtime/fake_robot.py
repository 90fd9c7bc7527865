"""A kinematic stand-in for a robot, for executor tests without physics.

The six joints ARE the flange pose: q = (x, y, z, yaw, pitch, roll) in world, rotation
``Rz Ry Rx``. A floor at ``floor_z_m`` pushes back on the tool tip (``tool_m`` below the
flange along the flange z axis) with a linear spring: the wrench is what a rigid probe on a
compliant floor would feel. Its effective mass at the flange is ``mass_kg`` along every
direction (a point mass), and its contact stiffness the floor's. It implements the ``Robot``
protocol structurally.
"""

from __future__ import annotations

import numpy as np


def _rot(yaw: float, pitch: float, roll: float) -> np.ndarray:
    cz, sz, cy, sy, cx, sx = (np.cos(yaw), np.sin(yaw), np.cos(pitch), np.sin(pitch),
                              np.cos(roll), np.sin(roll))
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    return rz @ ry @ rx


class FakeRobot:
    def __init__(self, q0: np.ndarray, floor_z_m: float = 0.0, stiffness_n_m: float = 2e4,
                 tool_m: float = 0.15, period_s: float = 0.001, mass_kg: float = 4.0) -> None:
        self.mass_kg = mass_kg
        self.q = np.array(q0, dtype=float)
        self.qdot = np.zeros(6)
        self.floor_z_m = floor_z_m
        self.k = stiffness_n_m
        self.tool_m = tool_m
        self.period = period_s
        self.t = 0.0
        self._p = np.zeros(3)
        self._r = np.zeros((3, 3))
        self._j = np.zeros((6, 6))
        self._w = np.zeros(6)
        self.stopped = False
        self._refresh()

    @property
    def control_period_s(self) -> float:
        return self.period

    @property
    def n_joints(self) -> int:
        return 6

    @property
    def time_s(self) -> float:
        return self.t

    def _refresh(self) -> None:
        x, y, z, yaw, pitch, roll = self.q
        self._p[:] = (x, y, z)
        self._r[:] = _rot(yaw, pitch, roll)
        self._j[:] = 0.0
        self._j[0:3, 0:3] = np.eye(3)
        ez = np.array([0, 0, 1.0])
        ey = _rot(yaw, 0, 0) @ np.array([0, 1.0, 0])
        ex = _rot(yaw, pitch, 0) @ np.array([1.0, 0, 0])
        self._j[3:6, 3] = ez
        self._j[3:6, 4] = ey
        self._j[3:6, 5] = ex
        tip = self._p + self._r @ np.array([0, 0, self.tool_m])
        depth = self.floor_z_m - tip[2]
        self._w[:] = 0.0
        if depth > 0:
            f = np.array([0, 0, self.k * depth])
            self._w[0:3] = f
            self._w[3:6] = np.cross(tip - self._p, f)

    def joint_positions(self) -> np.ndarray:
        return self.q

    def joint_velocities(self) -> np.ndarray:
        return self.qdot

    def flange_position(self) -> np.ndarray:
        return self._p

    def flange_rotation(self) -> np.ndarray:
        return self._r

    def flange_jacobian(self) -> np.ndarray:
        return self._j

    def wrench(self) -> np.ndarray:
        return self._w

    def wrench_raw(self) -> np.ndarray:
        return self._w

    def command_joint_velocities(self, qdot_rad_s: np.ndarray) -> None:
        self.qdot[:] = qdot_rad_s

    def joint_limits(self) -> tuple[np.ndarray, np.ndarray]:
        return np.full(6, -np.inf), np.full(6, np.inf)  # the pose coordinates have none

    def effective_mass_kg(self, direction: np.ndarray) -> float:
        return self.mass_kg

    @property
    def contact_stiffness_n_m(self) -> float:
        return self.k

    def step(self) -> None:
        self.q += self.qdot * self.period
        self.t += self.period
        self._refresh()

    def stop(self) -> None:
        self.qdot[:] = 0.0
        self.stopped = True
