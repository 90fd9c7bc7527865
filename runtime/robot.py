"""The Robot protocol: what a controller needs from a robot, and nothing else.

The simulator (``sim.MujocoRobot``) implements it now; a real driver will later. The
runtime only ever talks to this protocol, so it cannot read simulator ground truth by
accident.

Conventions (every implementation must keep them):

- Joint quantities are in [rad] and [rad/s], ordered as the task file's ``robot.joints``.
- The flange pose is the pose of the flange frame ``o2`` in the world frame: position
  [m] and a 3x3 rotation matrix (columns are the flange axes in world coordinates).
- The flange Jacobian is 6 x n: rows 0-2 map joint velocities to the linear velocity of
  the flange origin [m/s], rows 3-5 to the angular velocity [rad/s], both in world axes.
- The wrench is the wrench the *environment exerts on the tool* (the sensor is tared, so
  the tool's own weight is removed), in world axes: force [N] in 0-2, moment about the
  flange origin [N m] in 3-5. Pressing the tool down onto a floor gives ``Fz > 0``. It is
  dual to the twist of the Jacobian above: power = wrench . twist.
- The returned arrays are buffers the robot owns and overwrites at the next ``step``:
  read them, do not keep or modify them. Nothing here allocates per tick.

A robot may also be a :class:`WritesReadings`: it then writes the flange pose, Jacobian and
filtered wrench straight into the controller's input buffers at each ``step`` (as a
hardware interface writes its state into a controller's state handles), so that the tick
reads them where they are written instead of copying them in. A robot that is not one is
read by copies, with the same result.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


@runtime_checkable
class Robot(Protocol):
    """A 6-DOF (or n-DOF) arm with a wrist force/torque sensor, driven by joint velocities."""

    @property
    def control_period_s(self) -> float:
        """Length of one control period [s]; ``step`` advances time by exactly this."""
        ...

    @property
    def n_joints(self) -> int:
        """Number of driven joints."""
        ...

    @property
    def time_s(self) -> float:
        """Time since the episode began [s]."""
        ...

    def joint_positions(self) -> FloatArray:
        """Measured joint positions [rad], shape (n,)."""
        ...

    def joint_velocities(self) -> FloatArray:
        """Measured joint velocities [rad/s], shape (n,)."""
        ...

    def flange_position(self) -> FloatArray:
        """Flange origin in the world frame [m], shape (3,)."""
        ...

    def flange_rotation(self) -> FloatArray:
        """Flange orientation in the world frame, rotation matrix, shape (3, 3)."""
        ...

    def flange_jacobian(self) -> FloatArray:
        """Geometric Jacobian of the flange in world axes, shape (6, n): [linear; angular]."""
        ...

    def wrench(self) -> FloatArray:
        """Filtered, tared wrench of the environment on the tool, world axes, shape (6,).

        [Fx, Fy, Fz] in [N]; [Mx, My, Mz] in [N m] about the flange origin.
        """
        ...

    def wrench_raw(self) -> FloatArray:
        """The same wrench before the low-pass filter (tared, noise included), shape (6,)."""
        ...

    def command_joint_velocities(self, qdot_rad_s: FloatArray) -> None:
        """Set the joint velocity command [rad/s] for the next control period."""
        ...

    def step(self) -> None:
        """Advance one control period: apply the command, then refresh every reading.

        A real driver blocks until the next period; the simulator integrates physics.
        """
        ...

    def joint_limits(self) -> tuple[FloatArray, FloatArray]:
        """The lowest and highest position each joint may reach [rad], shapes (n,), -inf /
        inf where there is none. The runtime keeps the joints inside them, with a margin
        (runtime.joint_shaping)."""
        ...

    def effective_mass_kg(self, direction: FloatArray) -> float:
        """The arm's effective mass [kg] at the flange along the world unit ``direction``,
        at the current pose: ``(u^T J M^-1 J^T u)^-1`` (inf if it cannot move along it).
        The runtime asks it once per state entry, never per tick (runtime.impact)."""
        ...

    @property
    def contact_stiffness_n_m(self) -> float:
        """The stiffness [N/m] of the stiffest contact the tool meets in its cell, as
        measured for the scene (docs/impact.md); NaN if unknown: no impact-speed cap."""
        ...

    def stop(self) -> None:
        """Stop the robot now: zero the velocity command and hold the current position."""
        ...


@runtime_checkable
class WritesReadings(Protocol):
    """A robot that can write its readings into buffers the controller owns."""

    def write_readings_into(self, position: FloatArray, rotation: FloatArray,
                            jacobian: FloatArray, wrench: FloatArray) -> None:
        """From now on (each ``step``, ``reset``, restore) write the flange position (3,)
        [m], rotation (3, 3), Jacobian (6, n) and filtered wrench (6,) into these arrays,
        their values now copied in, and return these arrays from ``flange_position``,
        ``flange_rotation``, ``flange_jacobian`` and ``wrench``."""
        ...
