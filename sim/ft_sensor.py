"""The simulated wrist force/torque sensor: MuJoCo's reading made into what a real one gives.

MuJoCo's ``<force>``/``<torque>`` at the F/T site give the force and torque that the parent
(the flange) exerts on the tool subtree, in site axes, about the site origin (the flange
origin). The Robot protocol wants the environment's wrench on the tool in world axes: the
reading is rotated to world axes and subtracted from the tare (the same reading at home,
arm settled, no contact: the tool's weight). Then seeded Gaussian noise and the bias drift
(a random walk) are added (``raw``) and a moving average over ``filter_window_s`` gives
``filtered``. A real cell's sensor is imperfect in the ways :class:`FtSensorParams`
declares: each axis saturates at its range (clipped in the sensor's axes before the tare,
as a strain-gauge channel does: the tool's weight counts), a new reading comes every
``sample_period_s`` (held in between), and a reading is ``latency_s`` old (a delay line of
readings). By default the force is sampled every physics step, with no range, drift or
extra latency. MuJoCo computes sensors at the start of a step, so the wrench is one
timestep old, like a real sensor's latency.

The tare is exact for the force at any orientation (the weight is fixed in world axes) and
for the moment at the home orientation; tilting the tool by angle a away from home leaves
a moment error of about m g |c| a (0.2 kg, 50 mm, 0.03 rad: 3e-3 N m).

:meth:`FtSensor.sample` runs after every physics step of :class:`sim.robot.MujocoRobot`,
the inner loop of every sweep: nothing allocates (the readings live in preallocated arrays,
noise is drawn in blocks of ``_NOISE_BLOCK`` samples), views into ``MjData`` and the ring's
rows are made once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from sim.errors import SimError
from sim.physics import steps_of

FloatArray = NDArray[np.float64]

MAX_FILTER_WINDOW_S = 10.0
"""The longest moving-average window of the sensor model [s]."""

_NOISE_BLOCK = 4096
"""Noise samples drawn at once (per axis), refilled in place when used up."""


@dataclass(frozen=True)
class FtSensorParams:
    """The parameters of the simulated wrist F/T sensor (the task's ``dsl.model.SensorSpec``
    plus the noise seed, as the simulator takes them).

    ``filter_window_s``: moving-average window [s] (at least one timestep).
    ``noise_force_n`` [N], ``noise_torque_nm`` [N m]: standard deviation of the white
    Gaussian noise added per sample, per axis. ``seed``: seed of the noise generator.
    ``force_range_n`` [N], ``torque_range_nm`` [N m]: per-axis saturation (None: none).
    ``force_drift_n_per_s``, ``torque_drift_nm_per_s``: RMS change of the bias random walk
    over one second, per axis (a separate generator, so the noise stream of a seed does not
    depend on it). ``sample_period_s`` [s], ``latency_s`` [s]: whole numbers of timesteps.
    """

    filter_window_s: float = 0.010
    noise_force_n: float = 0.0
    noise_torque_nm: float = 0.0
    seed: int = 0
    force_range_n: float | None = None
    torque_range_nm: float | None = None
    force_drift_n_per_s: float = 0.0
    torque_drift_nm_per_s: float = 0.0
    sample_period_s: float = 0.001
    latency_s: float = 0.0


def _index(state: dict[str, Any], key: str, size: int) -> None:
    """ValueError unless ``state[key]`` is a whole number in ``[0, size)``."""
    value = state[key]
    if isinstance(value, bool) or not isinstance(value, int | float) or \
            not 0 <= value < size or value != int(value):
        raise ValueError(f"{key} = {value!r} is not an index from 0 to {size - 1}")


class FtSensor:
    """The sensor at site ``site`` (id; ``site_name`` for messages) of ``model``/``data``,
    with ``params``, sampled every physics step of ``dt`` [s].

    ``raw`` (shape (6,)): the latest sample (tared, noise included, world axes, moment about
    the site origin); ``filtered``: its moving average, which the owner computes once per
    control period as ``window_sum * inv_window`` (two arrays of this object, bound once,
    so that the control tick makes no call for it). Raises :class:`SimError` when the site
    has no force or torque sensor or a duration is not a whole number of timesteps.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, site: int, site_name: str,
                 params: FtSensorParams, dt: float) -> None:
        self._m = model
        self._site = site
        force_adr = self._sensor_adr(mujoco.mjtSensor.mjSENS_FORCE, site_name)
        torque_adr = self._sensor_adr(mujoco.mjtSensor.mjSENS_TORQUE, site_name)
        window = round(params.filter_window_s / dt) if math.isfinite(params.filter_window_s) \
            else 0
        if window < 1:
            raise SimError(f"filter_window_s = {params.filter_window_s} is below one timestep")
        if window * dt > MAX_FILTER_WINDOW_S:
            # The moving average keeps every sample of its window in memory.
            raise SimError(f"filter_window_s = {params.filter_window_s} is longer than the "
                           f"{MAX_FILTER_WINDOW_S:g} s the sensor model can average over")
        self._sample_steps = max(steps_of(params.sample_period_s, dt, "sample_period_s"), 1)
        self._hold = 0  # physics steps since the last new reading
        self._reading_line = np.zeros((steps_of(params.latency_s, dt, "sensor latency_s"), 6))
        self._reading_idx = 0
        self._delayed = np.zeros(6)
        self._sample = np.zeros(6)  # the sensor's current output: tared, noisy, drifted
        self._ranges: tuple[float, float] | None = None  # per-axis saturation, if any
        if params.force_range_n is not None or params.torque_range_nm is not None:
            self._ranges = (math.inf if params.force_range_n is None else params.force_range_n,
                            math.inf if params.torque_range_nm is None
                            else params.torque_range_nm)
        self._clipped = np.zeros(6)  # the reading in sensor axes after saturation
        self._drift_step = np.array([params.force_drift_n_per_s] * 3
                                    + [params.torque_drift_nm_per_s] * 3) * math.sqrt(
            self._sample_steps * dt)  # per-sample step of the random walk, so RMS(1 s) = drift
        self._drifting = bool(np.any(self._drift_step > 0.0))
        self._bias = np.zeros(6)
        self._drift_rng = np.random.default_rng((params.seed, 1))
        self._window = window
        self._ring = np.zeros((window, 6))
        self.window_sum = np.zeros(6)
        """The sum of the samples in the moving-average window (the ring's rows)."""
        self._ring_idx = 0
        self._rng = np.random.default_rng(params.seed)
        self._noise_scale = np.array([params.noise_force_n] * 3 + [params.noise_torque_nm] * 3)
        self._noise = np.zeros((_NOISE_BLOCK, 6))
        self._noise_idx = _NOISE_BLOCK
        self._tare = np.zeros(6)
        self.raw = np.zeros(6)
        self.filtered = np.zeros(6)
        self._reading = np.zeros(6)  # the sensor's reading in world axes, before the tare
        # Views into MjData and the buffers, made once (MjData's arrays never move).
        self._force_view = data.sensordata[force_adr : force_adr + 3]
        self._torque_view = data.sensordata[torque_adr : torque_adr + 3]
        self._rot_ft_view = data.site_xmat[site].reshape(3, 3)
        self._noise_rows = list(self._noise)  # row views, refilled in place
        self.inv_window = np.full(6, 1.0 / window)
        """1 / the window's samples, per axis: ``filtered = window_sum * inv_window``."""
        self._reading_f = self._reading[:3]
        self._reading_t = self._reading[3:]
        self._slots = list(self._ring)  # row views: the ring's slot i is self._slots[i]
        self._inv_window = 1.0 / window
        # The default sensor: sampled every step, no reading delay, no bias drift.
        self._plain = (self._sample_steps == 1 and not len(self._reading_line)
                       and not self._drifting)

    def _sensor_adr(self, kind: mujoco.mjtSensor, site_name: str) -> int:
        m = self._m
        for s in range(m.nsensor):
            if m.sensor_type[s] == kind and m.sensor_objid[s] == self._site:
                return int(m.sensor_adr[s])
        raise SimError(f"site '{site_name}' has no {str(kind).rsplit('_', 1)[-1].lower()} sensor")

    def filter_into(self, out: FloatArray) -> None:
        """Keep the moving average in ``out`` (shape (6,)) from now on, its value now copied
        in: a controller's input buffer, so that it reads the wrench where it is written
        (:meth:`sim.robot.MujocoRobot.write_readings_into`)."""
        if out.shape != (6,):
            raise ValueError(f"the filtered wrench needs shape (6,), not {out.shape}")
        out[:] = self.filtered
        self.filtered = out

    def clear_tare(self) -> None:
        """No tare: the output is the plain reading until :meth:`tare` (a new episode)."""
        self._tare[:] = 0.0

    def tare(self) -> None:
        """Tare at the reading now (the arm settled at home, no contact) and start afresh:
        an empty window, the delayed readings at rest, a new reading at the next step, no
        drift yet. The noise stream goes on where it was."""
        self._read_sensor()
        self._tare[:] = self._reading  # tare - reading = 0 at rest
        self._ring[:] = 0.0
        self.window_sum[:] = 0.0
        self._ring_idx = 0
        self.raw[:] = 0.0
        self.filtered[:] = 0.0
        self._reading_line[:] = self._reading  # the delayed readings start at rest
        self._reading_idx = 0
        self._hold = self._sample_steps - 1  # the first step takes a new reading
        self._sample[:] = 0.0
        self._bias[:] = 0.0

    def state(self) -> dict[str, Any]:
        """The sensor's part of a robot snapshot, JSON data: tare, filter, noise, delay line,
        drift."""
        return {
            "tare": self._tare.tolist(),
            "ring": self._ring.tolist(),
            "ring_idx": self._ring_idx,
            "raw": self.raw.tolist(),
            "noise": self._noise.tolist(),
            "noise_idx": self._noise_idx,
            "rng": self._rng.bit_generator.state,
            "reading_line": self._reading_line.tolist(),
            "reading_idx": self._reading_idx,
            "hold": self._hold,
            # The plain sensor's output is raw itself (it does not keep _sample).
            "sample": (self.raw if self._plain else self._sample).tolist(),
            "bias": self._bias.tolist(),
            "drift_rng": self._drift_rng.bit_generator.state,
        }

    def restore(self, state: dict[str, Any]) -> None:
        """Go on from :meth:`state` (of a sensor with the same parameters). ValueError if
        an index of the state is out of its buffer's range (a hand-edited snapshot; the
        run failed on it much later, an IndexError)."""
        _index(state, "ring_idx", self._window)
        _index(state, "noise_idx", _NOISE_BLOCK + 1)
        if "reading_line" in state:
            _index(state, "reading_idx", max(len(self._reading_line), 1))
            _index(state, "hold", self._sample_steps)
        self._tare[:] = state["tare"]
        self._ring[:] = state["ring"]
        self._ring_idx = int(state["ring_idx"])
        np.sum(self._ring, axis=0, out=self.window_sum)
        np.multiply(self.window_sum, self._inv_window, out=self.filtered)
        self.raw[:] = state["raw"]
        self._noise[:] = state["noise"]
        self._noise_idx = int(state["noise_idx"])
        self._rng.bit_generator.state = state["rng"]
        if "reading_line" in state:  # snapshots from before the delay lines have none
            self._reading_line[:] = np.asarray(state["reading_line"]).reshape(
                self._reading_line.shape)
            self._reading_idx = int(state["reading_idx"])
            self._hold = int(state["hold"])
            self._sample[:] = state["sample"]
            self._bias[:] = state["bias"]
            self._drift_rng.bit_generator.state = state["drift_rng"]
        else:
            self._sample[:] = self.raw

    def _read_sensor(self) -> None:
        """The F/T reading (flange on tool) rotated to world axes, into ``self._reading``;
        each axis saturated at its range first, in the sensor's own axes."""
        rot = self._rot_ft_view
        force, torque = self._force_view, self._torque_view
        if self._ranges is not None:
            f_max, t_max = self._ranges
            c = self._clipped
            np.clip(force, -f_max, f_max, out=c[:3])
            np.clip(torque, -t_max, t_max, out=c[3:])
            force, torque = c[:3], c[3:]
        rot.dot(force, out=self._reading_f)  # the method: np.dot without its dispatch
        rot.dot(torque, out=self._reading_t)

    def _new_sample(self) -> None:
        """The sensor's next output into ``self._sample``: the (delayed) reading tared, with
        noise and the drifting bias."""
        reading = self._reading
        line = self._reading_line
        if len(line):  # the reading of latency_s ago reaches the controller now
            row = line[self._reading_idx]
            np.copyto(self._delayed, row)
            np.copyto(row, reading)
            self._reading_idx = (self._reading_idx + 1) % len(line)
            reading = self._delayed
        self._hold += 1
        if self._hold < self._sample_steps:
            return  # between two readings the sensor's output holds
        self._hold = 0
        sample = self._sample
        np.subtract(self._tare, reading, out=sample)  # environment on tool
        if self._noise_idx >= _NOISE_BLOCK:
            self._refill_noise()
        sample += self._noise_rows[self._noise_idx]
        self._noise_idx += 1
        if self._drifting:
            self._bias += self._drift_rng.standard_normal(6) * self._drift_step
            sample += self._bias

    def _refill_noise(self) -> None:
        self._rng.standard_normal(out=self._noise)
        self._noise *= self._noise_scale
        self._noise_idx = 0

    def sample(self) -> None:
        """One physics step of the sensor: its output into the ring's next slot and
        ``raw``."""
        ring_sum = self.window_sum
        slot = self._slots[self._ring_idx]
        ring_sum -= slot  # the oldest sample leaves the window
        if self._ranges is None:  # _read_sensor without saturation, inline: a call a step
            self._rot_ft_view.dot(self._force_view, out=self._reading_f)
            self._rot_ft_view.dot(self._torque_view, out=self._reading_t)
        else:
            self._read_sensor()
        if self._plain:
            # A new reading every step, no delay, no drift (the default sensor): the sample
            # is made in its ring slot, the same operations as _new_sample without a copy
            # (the output between readings, _sample, is not needed: there is no between).
            np.subtract(self._tare, self._reading, out=slot)
            if self._noise_idx >= _NOISE_BLOCK:
                self._refill_noise()
            slot += self._noise_rows[self._noise_idx]
            self._noise_idx += 1
        else:
            self._new_sample()
            slot[:] = self._sample
        ring_sum += slot
        self.raw[:] = slot
        self._ring_idx += 1
        if self._ring_idx == self._window:
            self._ring_idx = 0
            np.add.reduce(self._ring, axis=0, out=ring_sum)  # drop accumulated round-off
