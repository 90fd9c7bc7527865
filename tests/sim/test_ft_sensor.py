"""FtSensor on its own: a 0.2 kg tool hanging under a wrist site on a small model.

The sign and frame of a reading, the tare, saturation, the sample rate, the reading's
latency, seeded noise, drift, the moving average, the snapshot, and the refusals. The same
effects through MujocoRobot, against a run without them, are tests/sim/test_cell_effects.py.
"""

from __future__ import annotations

import json
import math
from typing import Any

import mujoco
import numpy as np
import pytest

from sim import SimError
from sim.ft_sensor import MAX_FILTER_WINDOW_S, FtSensor, FtSensorParams

_TOOL_MASS_KG = 0.2
_G = 9.81
_WRIST = f"""<mujoco>
<option timestep="0.001" gravity="0 0 -{_G}"/>
<worldbody>
<body name="wrist" pos="0 0 0.5">
  <site name="ft"/>
  <site name="bare" pos="0 0 0.1"/>
  <body name="tool" pos="0 0 -0.05">
    <geom type="box" size="0.01 0.01 0.01" mass="{_TOOL_MASS_KG}"/>
  </body>
</body>
</worldbody>
<sensor><force site="ft"/><torque site="ft"/></sensor>
</mujoco>"""


def _sensor(**params: Any) -> tuple[FtSensor, mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_string(_WRIST)
    data = mujoco.MjData(model)
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "ft")
    sensor = FtSensor(model, data, site, "ft", FtSensorParams(**params),
                      float(model.opt.timestep))
    mujoco.mj_forward(model, data)
    return sensor, model, data


def _run(sensor: FtSensor, model: mujoco.MjModel, data: mujoco.MjData, steps: int
         ) -> np.ndarray:
    """``steps`` physics steps, the sensor sampled after each: raw and filtered, (steps, 12)."""
    out = []
    for _ in range(steps):
        mujoco.mj_step(model, data)
        sensor.sample()
        np.multiply(sensor.window_sum, sensor.inv_window, out=sensor.filtered)
        out.append(np.concatenate([sensor.raw, sensor.filtered]))
    return np.array(out)


def test_untared_the_reading_is_the_environment_on_the_tool_in_world_axes() -> None:
    """Without a tare the output is gravity's pull on the tool: -m g along world z."""
    sensor, model, data = _sensor()
    sensor.clear_tare()
    raw = _run(sensor, model, data, 5)[-1, :6]
    assert raw[:3] == pytest.approx([0.0, 0.0, -_TOOL_MASS_KG * _G], abs=1e-9)
    assert raw[3:] == pytest.approx([0.0, 0.0, 0.0], abs=1e-9)


def test_the_tare_zeroes_the_tool_weight_and_the_filter_starts_empty() -> None:
    sensor, model, data = _sensor()
    sensor.tare()
    assert np.array_equal(sensor.raw, np.zeros(6))
    assert np.array_equal(sensor.window_sum, np.zeros(6))
    rows = _run(sensor, model, data, 30)
    assert np.array_equal(rows, np.zeros_like(rows))  # the same reading: tare - reading = 0


def test_each_axis_saturates_at_its_range_before_the_tare() -> None:
    """The channel carries the weight (1.96 N): with a 1 N range it reads 1 N."""
    sensor, model, data = _sensor(force_range_n=1.0, torque_range_nm=1e-3)
    sensor.clear_tare()
    raw = _run(sensor, model, data, 3)[-1, :6]
    assert raw[2] == pytest.approx(-1.0)


def test_noise_is_seeded_per_axis_and_the_moving_average_reduces_it() -> None:
    def series(seed: int) -> np.ndarray:
        sensor, model, data = _sensor(noise_force_n=0.5, noise_torque_nm=0.02, seed=seed,
                                      filter_window_s=0.010)
        sensor.tare()
        return _run(sensor, model, data, 5000)

    a = series(4)
    assert np.array_equal(a, series(4))
    assert not np.array_equal(a, series(5))
    assert np.std(a[:, 2]) == pytest.approx(0.5, rel=0.05)
    assert np.std(a[:, 4]) == pytest.approx(0.02, rel=0.05)
    assert np.std(a[20:, 8]) == pytest.approx(0.5 / math.sqrt(10), rel=0.1)
    # The moving average is the mean of the last ten raw samples.
    assert a[100, 6:] == pytest.approx(a[91:101, :6].mean(axis=0), abs=1e-12)


def test_a_slow_sensor_holds_its_output_between_readings() -> None:
    sensor, model, data = _sensor(noise_force_n=0.3, sample_period_s=0.004, seed=2)
    sensor.tare()
    raw = _run(sensor, model, data, 40)[:, 0]
    changes = int(np.count_nonzero(np.diff(raw)))
    assert changes == 9  # one new reading every fourth step: at steps 1, 5, ..., 37


def test_a_reading_reaches_the_output_latency_later() -> None:
    sensor, model, data = _sensor(latency_s=0.003)
    sensor.tare()
    tool = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "tool")
    model.body_mass[tool] *= 2.0  # the next step reads twice the weight
    fz = _run(sensor, model, data, 6)[:, 2]
    assert np.array_equal(fz[:3], np.zeros(3))
    assert fz[3:] == pytest.approx([-_TOOL_MASS_KG * _G] * 3)


def test_drift_is_a_random_walk_that_leaves_the_noise_stream_alone() -> None:
    def series(drift: float) -> np.ndarray:
        sensor, model, data = _sensor(noise_force_n=0.1, force_drift_n_per_s=drift, seed=3)
        sensor.tare()
        return _run(sensor, model, data, 4000)[:, :3]

    bias = series(0.5) - series(0.0)
    assert 0.2 < np.abs(bias[-1]).max() < 4.0  # RMS 0.5 N per second over 4 s: std 1 N
    assert np.abs(np.diff(bias, axis=0)).max() < 0.1


def test_the_default_sensors_fast_path_gives_the_general_paths_bits() -> None:
    """The plain sensor makes its sample in the ring slot; the general path (delay line,
    hold, drift, all idle here) must give the same numbers bit for bit."""
    fast, model, data = _sensor(noise_force_n=0.2, noise_torque_nm=0.01, seed=9)
    fast.tare()
    general, model2, data2 = _sensor(noise_force_n=0.2, noise_torque_nm=0.01, seed=9)
    general.tare()
    general._plain = False
    assert fast._plain
    assert np.array_equal(_run(fast, model, data, 5000), _run(general, model2, data2, 5000))


def test_a_snapshot_resumes_the_sensor_exactly() -> None:
    sensor, model, data = _sensor(noise_force_n=0.3, force_drift_n_per_s=0.2,
                                  sample_period_s=0.002, latency_s=0.003, seed=3)
    sensor.tare()
    _run(sensor, model, data, 4100)  # past a refill of the noise block
    state = json.loads(json.dumps(sensor.state()))
    physics = (data.qpos.copy(), float(data.time))
    first = _run(sensor, model, data, 300)
    sensor.restore(state)
    data.qpos[:], data.time = physics
    mujoco.mj_forward(model, data)
    assert np.array_equal(_run(sensor, model, data, 300), first)


@pytest.mark.parametrize(("params", "message"), [
    ({"filter_window_s": 0.0004}, r"filter_window_s = 0\.0004 is below one timestep"),
    ({"filter_window_s": math.inf}, "is below one timestep"),
    ({"filter_window_s": MAX_FILTER_WINDOW_S + 1.0}, "is longer than the 10 s"),
    ({"sample_period_s": 0.0025}, r"sample_period_s = 0\.0025 is not a whole number"),
    ({"latency_s": -0.001}, r"sensor latency_s = -0\.001 is not a whole number"),
])
def test_bad_durations_are_refused(params: dict[str, float], message: str) -> None:
    with pytest.raises(SimError, match=message):
        _sensor(**params)


def test_a_site_without_the_sensors_is_named() -> None:
    model = mujoco.MjModel.from_xml_string(_WRIST)
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "bare")
    with pytest.raises(SimError, match="site 'bare' has no force sensor"):
        FtSensor(model, mujoco.MjData(model), site, "bare", FtSensorParams(), 0.001)
