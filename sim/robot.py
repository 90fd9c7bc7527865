"""``MujocoRobot``: the runtime's ``Robot`` protocol on a MuJoCo arm with a wrist F/T sensor.

Drive: like an industrial position interface, each joint velocity command [rad/s] is
integrated into the joint position servo references every physics step (substeps when
the control period spans several timesteps), clamped to the joint speed limit; each
reference stays inside its joint's range and a servo's ``ctrlrange``
(:mod:`sim.joint_limits`), so it never winds up past a limit. An arm whose joints have
torque motors or no actuators is driven to the same references by a joint-space impedance
computed every physics step (:class:`sim.arm_drive.ImpedanceDrive`), written into
``qfrc_applied``. Before the settle at ``reset`` every joint's gain is checked against the
physics step (:mod:`sim.home`; ``UnstableGainError`` names the joint, the gain, the bound
and the fix).

Interface latency (``latency_s``): a joint command takes effect that long after it is
sent. The command goes through a delay line of physics steps (a ring of commands): at each
step the command of ``latency_s`` ago is integrated. ``stop`` empties the line: a
protective stop is the robot controller's own act, not a command through the interface.

Readings: the wrist F/T sensor model (:mod:`sim.ft_sensor`: tare, saturation, sample rate,
latency, noise, drift, the moving average) samples after every physics step; the kinematic
readings (:mod:`sim.kinematic_readings`) are recomputed after the last substep and match
the measured joint positions. A snapshot (``save_state``) holds the physics state
(:class:`sim.simulation.MujocoSim`), the references, the command's delay line and the
sensor's state.

Nothing here allocates per tick. ``step`` is the inner loop of every sweep, so it calls as
few numpy functions as it can (about 20; each costs ~0.3 us, as much as the arithmetic):
each part above keeps its own preallocated arrays and views into ``MjData``, made once, and
the robot binds each part's per-step method and arrays once, so that a step makes the calls
it made when they were its own methods and follows no attribute chain; the divergence
check (:mod:`sim.divergence`) reads MuJoCo's warning counters through one live view.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from sim.arm_drive import (
    IMPEDANCE_MAX_JOINT_ACCEL_RAD_S2,
    GainReport,
    ImpedanceDrive,
    joint_drive,
    stability_problems,
)
from sim.divergence import DivergenceCheck
from sim.effective_mass import effective_mass_kg
from sim.errors import SimDivergedError, SimError, UnstableGainError
from sim.ft_sensor import FtSensor, FtSensorParams
from sim.home import SETTLE_TIME_S, drive_at_home, tool_in_contact
from sim.joint_limits import reference_bounds, reference_room, reference_step_max
from sim.kinematic_readings import KinematicReadings
from sim.physics import steps_of
from sim.simulation import MujocoSim
from sim.ur5e import UR5E_MAX_JOINT_SPEED_RAD_S

FloatArray = NDArray[np.float64]

# The longest control period the simulated robot accepts [s].
MAX_CONTROL_PERIOD_S = 1.0
HOME_RANGE_SLACK_RAD = 1e-9
"""How far past a joint's range a home may be [rad]: a home written in degrees, at the
range's end, converts to radians a few ulps away from MuJoCo's own conversion of it."""


class MujocoRobot:
    """A MuJoCo arm driven through joint position servos, seen through the Robot protocol.

    ``sim``: the episode's model and data. ``joint_names``: the driven joints, each with one
    position actuator on it. ``flange_site``: the flange frame. ``ft_site``: the site of the
    ``<force>`` and ``<torque>`` sensors (between flange and tool, at the flange origin).
    ``control_period_s`` [s]: a whole number of timesteps. ``max_joint_speed_rad_s``
    [rad/s]: commands are clamped to it (UR5e datasheet value by default).
    ``latency_s`` [s]: the command's delay, a whole number of timesteps.
    ``on_physics_step``: called after every physics step (the ground truth's probe samples
    the contacts there, at the physics rate; not part of the protocol).
    ``contact_stiffness_n_m`` [N/m]: the stiffest contact of the scene, as measured
    (docs/impact.md); NaN: not measured (the runtime then caps no speed).
    """

    def __init__(
        self,
        sim: MujocoSim,
        joint_names: Sequence[str],
        flange_site: str,
        ft_site: str,
        control_period_s: float,
        sensor: FtSensorParams,
        max_joint_speed_rad_s: float = UR5E_MAX_JOINT_SPEED_RAD_S,
        latency_s: float = 0.0,
        on_physics_step: Callable[[], None] | None = None,
        contact_stiffness_n_m: float = math.nan,
    ) -> None:
        self._sim = sim
        self._contact_stiffness = float(contact_stiffness_n_m)
        m = sim.model
        self._m, self._d = m, sim.data
        dt = float(m.opt.timestep)
        substeps = steps_of(control_period_s, dt, "control_period_s", least=1)
        if control_period_s > MAX_CONTROL_PERIOD_S:
            # One control tick steps the physics substeps times: 1e305 s would never return.
            raise SimError(f"control_period_s = {control_period_s} is longer than the "
                           f"{MAX_CONTROL_PERIOD_S:g} s the simulated controller may wait")
        self._substeps = substeps
        self._period = substeps * dt
        self._dt = dt
        self._max_speed = float(max_joint_speed_rad_s)
        n = len(joint_names)
        self._n = n
        joints = [sim.id_of(mujoco.mjtObj.mjOBJ_JOINT, j) for j in joint_names]
        self._qadr = np.array([m.jnt_qposadr[j] for j in joints], dtype=np.intp)
        self._vadr = np.array([m.jnt_dofadr[j] for j in joints], dtype=np.intp)
        self._joint_names = list(joint_names)
        kind, actuations = joint_drive(m, joints)
        self.drive = kind
        self._impedance = kind == "impedance"
        self._servo_kp = [a.kp for a in actuations]
        self._act = np.array([a.actuator for a in actuations], dtype=np.intp)
        self.bandwidth_hz = 0.0  # the impedance's, chosen at reset from the arm at home
        self.flange_mass_kg = math.nan
        self.gains: list[GainReport] = []
        self._q_lo, self._q_hi = reference_bounds(m, joints, actuations)  # sim.joint_limits
        self._flange = sim.id_of(mujoco.mjtObj.mjOBJ_SITE, flange_site)
        self._ft = sim.id_of(mujoco.mjtObj.mjOBJ_SITE, ft_site)
        ft = FtSensor(m, sim.data, self._ft, ft_site, sensor, dt)
        self._ft_sensor = ft
        # What step needs of the sensor, bound once: one call a physics step, no chains.
        self._sample_wrench = ft.sample
        self._ring_sum, self._inv_window_6 = ft.window_sum, ft.inv_window
        self._raw, self._filtered = ft.raw, ft.filtered

        self._cmd_line = np.zeros((steps_of(latency_s, dt, "latency_s"), n))
        self._cmd_idx = 0

        self._q_ref = np.zeros(n)
        self._impedance_drive = ImpedanceDrive(m, sim.data, self._qadr, self._vadr, self._q_ref,
                                            [a.torque_limit_nm for a in actuations], dt)
        self._impedance_torque = self._impedance_drive.torque  # bound once: a call a step
        self._qdot_cmd = np.zeros(n)
        self._qdot_grow = np.zeros(n)  # the impedance's bound on the next command [rad/s]
        self._dq = np.zeros(n)
        self._t0 = 0.0
        self._diverged = False
        # Views into MjData and the buffers, made once (MjData's arrays never move).
        d = self._d
        self._ctrl = d.ctrl
        readings = KinematicReadings(m, d, self._qadr, self._vadr, self._flange)
        self._readings = readings
        self._refresh_kinematics = readings.refresh  # bound once: a call a period
        self._q, self._qd, self._pos = readings.q, readings.qd, readings.pos
        self._rot, self._jac = readings.rot, readings.jac
        self._physics_bad = DivergenceCheck(d).diverged  # bound once: a call a period
        # Per-element bounds and factors as arrays: a ufunc with a Python float converts it
        # every call (~0.3 us); with an array of the same values it computes the same.
        self._speed_hi = np.full(n, self._max_speed)
        self._speed_lo = -self._speed_hi
        # The square of the limit, less room for the rounding of a dot product (~1e-15).
        self._speed_sq = self._max_speed * self._max_speed * (1.0 - 1e-9)
        self._dt_n = np.full(n, dt)
        self._q_bounded = bool(np.isfinite(self._q_lo).any() or np.isfinite(self._q_hi).any())
        self._lo_list, self._hi_list = self._q_lo.tolist(), self._q_hi.tolist()
        self._ref_step_max = reference_step_max(self._max_speed, dt)
        self._ref_room = -1.0  # the references' room to their bounds [rad]; < 0: look
        self._delayed_cmd = bool(len(self._cmd_line))
        self._on_physics_step = on_physics_step
        self._on_period: Callable[[], None] | None = None
        """Called after every control period (a subclass's truth probe; not the protocol)."""
        self._refresh_kinematics()

    # --- Robot protocol -------------------------------------------------------------

    @property
    def control_period_s(self) -> float:
        """Length of one control period [s]."""
        return self._period

    @property
    def n_joints(self) -> int:
        """Number of driven joints."""
        return self._n

    @property
    def time_s(self) -> float:
        """Time since ``reset`` finished settling [s]."""
        return float(self._d.time) - self._t0

    def joint_positions(self) -> FloatArray:
        """Measured joint positions [rad], shape (n,)."""
        return self._q

    def joint_velocities(self) -> FloatArray:
        """Measured joint velocities [rad/s], shape (n,)."""
        return self._qd

    def flange_position(self) -> FloatArray:
        """Flange origin in world [m], shape (3,)."""
        return self._pos

    def flange_rotation(self) -> FloatArray:
        """Flange rotation matrix in world, shape (3, 3)."""
        return self._rot

    def flange_jacobian(self) -> FloatArray:
        """Geometric flange Jacobian, world axes, shape (6, n): [linear; angular]."""
        return self._jac

    def wrench(self) -> FloatArray:
        """Filtered, tared wrench of the environment on the tool, world axes, about the flange."""
        return self._filtered

    def wrench_raw(self) -> FloatArray:
        """The wrench before the moving average (tared, noise included), shape (6,)."""
        return self._raw

    def write_readings_into(self, position: FloatArray, rotation: FloatArray,
                            jacobian: FloatArray, wrench: FloatArray) -> None:
        """From now on write the flange position (3,) [m], rotation (3, 3), Jacobian (6, n)
        and filtered wrench (6,) into these arrays, the controller's input buffers (the
        protocol's ``WritesReadings``), and return them from the readings above: the
        controller then reads them where they are written, with no copy a tick.
        ValueError, and nothing rebound, if an array's shape is not the reading's."""
        for name, given, now in (("position", position, self._pos),
                                 ("rotation", rotation, self._rot),
                                 ("jacobian", jacobian, self._jac),
                                 ("filtered wrench", wrench, self._filtered)):
            if given.shape != now.shape:
                raise ValueError(f"the {name} needs shape {now.shape}, not {given.shape}")
        self._readings.write_into(position, rotation, jacobian)
        self._ft_sensor.filter_into(wrench)
        self._pos, self._rot, self._jac = position, rotation, jacobian
        self._filtered = wrench

    def command_joint_velocities(self, qdot_rad_s: FloatArray) -> None:
        """Set the joint velocity command [rad/s], clamped to the joint speed limit. Under
        snapfit's impedance drive the whole command is scaled instead (its direction kept,
        or the tool would leave its path) so that no joint's speed passes the last
        command's plus what ``IMPEDANCE_MAX_JOINT_ACCEL_RAD_S2`` allows in one period, nor
        the limit."""
        lim = self._max_speed
        if self._impedance:  # the whole command scaled, its direction kept
            grow = self._qdot_grow
            np.abs(self._qdot_cmd, out=grow)
            grow += IMPEDANCE_MAX_JOINT_ACCEL_RAD_S2 * self._period
            np.minimum(grow, lim, out=grow)
            asked = self._qdot_cmd
            np.abs(qdot_rad_s, out=asked)
            np.maximum(asked, 1e-12, out=asked)
            np.divide(grow, asked, out=grow)  # how much of the command each joint allows
            np.multiply(qdot_rad_s, min(1.0, float(grow.min())), out=self._qdot_cmd)
            return
        # Every joint below the limit, as the root of qdot . qdot shows for most commands:
        # the clamp would be an identity, a copy gives its values (NaN fails the test).
        if float(qdot_rad_s.dot(qdot_rad_s)) < self._speed_sq:
            self._qdot_cmd[:] = qdot_rad_s
            return
        # np.clip's Python wrapper costs ~2 us; the two ufuncs give the same values.
        np.maximum(qdot_rad_s, self._speed_lo, out=self._qdot_cmd)
        np.minimum(self._qdot_cmd, self._speed_hi, out=self._qdot_cmd)

    def step(self) -> None:
        """Integrate the command into the servo references and advance one control period."""
        if self._diverged:
            raise SimDivergedError(self.time_s, "step() after divergence")
        m, d = self._m, self._d
        q_ref, dq, ctrl, act = self._q_ref, self._dq, self._ctrl, self._act
        line = self._cmd_line
        np.multiply(self._qdot_cmd, self._dt_n, out=dq)  # the command holds for the period
        on_step = self._on_physics_step
        for _ in range(self._substeps):
            if self._delayed_cmd:  # the command of latency_s ago takes effect now
                row = line[self._cmd_idx]
                np.multiply(row, self._dt_n, out=dq)
                row[:] = self._qdot_cmd
                self._cmd_idx = (self._cmd_idx + 1) % len(line)
            q_ref += dq
            if self._q_bounded:  # max(x, -inf) and min(x, inf) are x (NaN stays NaN)
                # The clamp only where a reference may have reached a bound: far from every
                # bound it is an identity (~0.6 us a step saved); the room is counted down
                # by the most a step can move a reference and looked at again when spent.
                self._ref_room -= self._ref_step_max
                if self._ref_room < 0.0:
                    np.maximum(q_ref, self._q_lo, out=q_ref)
                    np.minimum(q_ref, self._q_hi, out=q_ref)
                    self._ref_room = reference_room(q_ref, self._lo_list, self._hi_list)
            if self._impedance:
                self._impedance_torque(dq)
            else:
                ctrl[act] = q_ref
            mujoco.mj_step(m, d)
            self._sample_wrench()
            if on_step is not None:
                on_step()
        np.multiply(self._ring_sum, self._inv_window_6, out=self._filtered)
        if self._physics_bad():
            self._diverge()
        self._refresh_kinematics()
        if self._on_period is not None:
            self._on_period()

    def joint_limits(self) -> tuple[FloatArray, FloatArray]:
        """The joints' ranges [rad] (a position servo's ctrlrange, where narrower), -inf /
        inf for an unlimited joint: the same bounds the servo references are kept in."""
        return self._q_lo.copy(), self._q_hi.copy()

    def effective_mass_kg(self, direction: FloatArray) -> float:
        """The arm's effective mass [kg] at the flange along the world unit ``direction``,
        now: ``(u^T J M^-1 J^T u)^-1`` (sim.effective_mass), tool included."""
        return effective_mass_kg(self._m, self._d, self._flange, direction)

    @property
    def contact_stiffness_n_m(self) -> float:
        """The stiffest contact of the scene [N/m] as measured (docs/impact.md); NaN if none."""
        return self._contact_stiffness

    def stop(self) -> None:
        """Zero the command and hold the measured position."""
        self._qdot_cmd[:] = 0.0
        self._cmd_line[:] = 0.0
        self._q_ref[:] = self._d.qpos[self._qadr]
        self._ref_room = -1.0  # the references were set: the next step looks at them

    # --- simulator-only -------------------------------------------------------------

    @property
    def diverged(self) -> bool:
        """True once the physics went non-finite or MuJoCo reported bad qpos/qvel/qacc."""
        return self._diverged

    @property
    def servo_references(self) -> FloatArray:
        """Current joint position references [rad] of the servos, shape (n,)."""
        return self._q_ref

    def reset(self, home_q: Sequence[float]) -> None:
        """Start an episode at ``home_q`` [rad]: settle, check no tool contact, tare.

        Raises :class:`SimError` if the tool touches anything at home (the tare would be
        wrong).
        """
        m, d = self._m, self._d
        mujoco.mj_resetData(m, d)
        home = np.asarray(home_q, dtype=float)
        if home.shape != (self._n,):
            raise SimError(f"home_q has {home.size} values; the robot has {self._n} joints")
        slack = HOME_RANGE_SLACK_RAD
        i = next((i for i in range(self._n)
                  if not self._q_lo[i] - slack <= home[i] <= self._q_hi[i] + slack), None)
        if i is not None:
            raise SimError(
                f"joint '{self._joint_names[i]}' is at {math.degrees(home[i]):.6g} deg at home, "
                f"outside its range {math.degrees(self._q_lo[i]):.6g} .. "
                f"{math.degrees(self._q_hi[i]):.6g} deg (the arm's joint range, within its "
                f"servo's control range): the servo would pull it there at the first step; "
                f"give a home inside the range")
        d.qpos[self._qadr] = home
        self._q_ref[:] = home
        self._ref_room = -1.0
        self._qdot_cmd[:] = 0.0
        if not self._impedance:
            d.ctrl[self._act] = home
        self._ft_sensor.clear_tare()
        self._diverged = False
        mujoco.mj_forward(m, d)
        at_home = drive_at_home(m, d, self._flange, self._joint_names, self.drive,
                                self._servo_kp, self._vadr, self._dt)
        self.flange_mass_kg, self.bandwidth_hz = at_home.flange_mass_kg, at_home.bandwidth_hz
        self._impedance_drive.w2, self._impedance_drive.kd = at_home.w2, at_home.kd
        self.gains = at_home.gains
        problems = stability_problems(self.gains, self._dt)
        if problems:
            raise UnstableGainError(problems)
        self._dq[:] = 0.0
        for _ in range(round(SETTLE_TIME_S / self._dt)):
            if self._impedance:
                self._impedance_torque(self._dq)
            mujoco.mj_step(m, d)
        if self._physics_bad():
            self._diverge()
        if tool_in_contact(m, d, int(m.site_bodyid[self._ft])):
            raise SimError("the tool is in contact at home; cannot tare the F/T sensor")
        self._ft_sensor.tare()
        self._cmd_line[:] = 0.0
        self._cmd_idx = 0
        self._t0 = float(d.time)
        self._refresh_kinematics()

    def save_state(self) -> dict[str, Any]:
        """A JSON-serialisable snapshot: physics state, servo references, the command's
        delay line and the sensor's state (:meth:`sim.ft_sensor.FtSensor.state`)."""
        return {
            "physics": self._sim.physics_state(),
            "q_ref": self._q_ref.tolist(),
            "qdot_cmd": self._qdot_cmd.tolist(),
            "t0": self._t0,
            "diverged": self._diverged,
            "cmd_line": self._cmd_line.tolist(),
            "cmd_idx": self._cmd_idx,
            **self._ft_sensor.state(),
        }

    def restore_state(self, state: dict[str, Any]) -> None:
        """Resume from a :meth:`save_state` snapshot of a robot on the same model."""
        self._sim.restore_physics_state(state["physics"])
        self._q_ref[:] = state["q_ref"]
        self._qdot_cmd[:] = state["qdot_cmd"]
        self._ref_room = -1.0
        self._t0 = float(state["t0"])
        self._ft_sensor.restore(state)
        self._diverged = bool(state["diverged"])
        if "cmd_line" in state:  # snapshots from before the delay lines have none
            self._cmd_line[:] = np.asarray(state["cmd_line"]).reshape(self._cmd_line.shape)
            cmd_idx = int(state["cmd_idx"])
            if not 0 <= cmd_idx < max(len(self._cmd_line), 1):
                raise ValueError(f"cmd_idx = {cmd_idx} is not an index of the command's "
                                 f"delay line ({len(self._cmd_line)} steps)")
            self._cmd_idx = cmd_idx
        # A snapshot's commands faster than this robot's limit (another task's) move the
        # references further a step: the clamp's skip counts with that.
        self._ref_step_max = reference_step_max(self._max_speed, self._dt, self._qdot_cmd,
                                                self._cmd_line)
        if not self._impedance:
            self._d.ctrl[self._act] = self._q_ref
        mujoco.mj_forward(self._m, self._d)
        self._refresh_kinematics()

    # --- internals ------------------------------------------------------------------

    def _diverge(self) -> None:
        """The physics diverged (:mod:`sim.divergence`): set the flag and raise."""
        self._diverged = True
        raise SimDivergedError(self.time_s, "non-finite state or MuJoCo instability warning")
