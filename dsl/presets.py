"""Presets of real cells: wrist F/T sensors and robot control interfaces, from datasheets.

A task names a preset and gets its fields; a field written in the task overrides the
preset's value (``sensor preset ur_e_series, filter 10 ms`` / YAML ``sensor: {preset:
ur_e_series, filter: 10 ms}``; ``interface ur_e_series`` in the robot block / YAML
``robot: {interface: ur_e_series, ...}``). This module is the one table of them: each entry
maps model fields (``dsl.scene_spec.SensorSpec``, ``dsl.robot_spec.RobotSpec``) to SI values, with
its source beside it. Only what a source states is in an entry; everything else stays the
task's to declare (a datasheet states no bias drift, so no preset sets one).

How datasheet figures become fields: a range is the per-axis saturation
(``force_range_n``); "precision" (UR) and "signal noise" (Robotiq) are taken as the
standard deviation of the per-sample noise, the demanding reading of a figure that does
not say whether it is one or two sigma; a data rate is the sample period; an interface's
cycle is the control period.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from dsl.name_suggestions import did_you_mean

SENSOR_PRESETS: dict[str, dict[str, float]] = {
    # The F/T sensor built into the UR e-series tool flange. UR5e datasheet (Universal
    # Robots, "UR5e technical specifications"), force/torque sensor: force x-y-z range
    # 50.0 N, precision 3.5 N, accuracy 4.0 N; torque x-y-z range 10.0 N m, precision
    # 0.20 N m, accuracy 0.30 N m. Its readings reach an external controller through RTDE
    # at the controller's 500 Hz (UR's RTDE guide, e-series): one every 2 ms.
    "ur_e_series": {
        "force_range_n": 50.0,
        "torque_range_nm": 10.0,
        "noise_force_n": 3.5,
        "noise_torque_nm": 0.20,
        "sample_period_s": 0.002,
    },
    # Robotiq FT 300-S, the wrist F/T sensor most often fitted to UR cobots. Robotiq
    # "FT 300-S Force Torque Sensor, instruction manual", specifications: measuring range
    # +-300 N, +-30 N m; signal noise 0.1 N, 0.005 N m; data stream at 100 Hz.
    "robotiq_ft300s": {
        "force_range_n": 300.0,
        "torque_range_nm": 30.0,
        "noise_force_n": 0.1,
        "noise_torque_nm": 0.005,
        "sample_period_s": 0.010,
    },
}
"""Sensor preset name -> ``dsl.scene_spec.SensorSpec`` field -> SI value."""

INTERFACE_PRESETS: dict[str, dict[str, float]] = {
    # UR e-series through RTDE: the controller runs at 500 Hz (UR e-series datasheet,
    # "500 Hz control frequency"; RTDE guide), so a command period of 2 ms. UR states no
    # latency; a command sent in one cycle is taken in the next and reaches the joints a
    # cycle later, so 2 cycles, 4 ms (the "few ms" measured for RTDE round trips).
    "ur_e_series": {
        "control_period_s": 0.002,
        "latency_s": 0.004,
    },
    # A 1 kHz torque-controlled arm: Franka Control Interface (FCI documentation,
    # "real-time control at 1 kHz"; a command must arrive within the 1 ms cycle and is
    # applied in the next one): period 1 ms, latency 1 ms.
    "franka_fci": {
        "control_period_s": 0.001,
        "latency_s": 0.001,
    },
}
"""Interface preset name -> ``dsl.robot_spec.RobotSpec`` field -> SI value."""

# Which model field names a preset, and its table: model class name -> (field, table, noun).
_BY_MODEL: dict[str, tuple[str, dict[str, dict[str, float]], str]] = {
    "SensorSpec": ("preset", SENSOR_PRESETS, "sensor preset"),
    "RobotSpec": ("interface", INTERFACE_PRESETS, "interface preset"),
}


def preset_values(model_name: str, fields: Mapping[str, Any]) -> dict[str, float]:
    """The fields the preset named in ``fields`` gives (empty: none named, or unknown)."""
    entry = _BY_MODEL.get(model_name)
    if entry is None:
        return {}
    name = fields.get(entry[0])
    return dict(entry[1].get(name, {})) if isinstance(name, str) else {}


def preset_problem(model_name: str, name: str) -> str | None:
    """Why ``name`` is no preset of the model's table (with a "did you mean"), or None."""
    _, table, noun = _BY_MODEL[model_name]
    if name in table:
        return None
    return (f"unknown {noun} '{name}'{did_you_mean(name, list(table))}; presets are "
            f"{', '.join(table)}")


def preset_fillable(model_name: str, fields: Mapping[str, Any]) -> set[str]:
    """The fields a front end need not require of a section whose ``fields`` name a preset:
    the preset's own, or, for a name no table knows, those any preset could give (so the
    one mistake, the name, is the one error reported)."""
    entry = _BY_MODEL.get(model_name)
    if entry is None or not isinstance(fields.get(entry[0]), str):
        return set()
    table = entry[1]
    name = fields[entry[0]]
    if name in table:
        return set(table[name])
    return {f for values in table.values() for f in values}


def apply_preset(model_name: str, data: Any) -> Any:
    """``data`` (a model's raw fields) with the named preset's values where the data has
    none. Raises ValueError for an unknown preset, listing the known ones."""
    entry = _BY_MODEL[model_name]
    if not isinstance(data, dict) or data.get(entry[0]) is None:
        return data
    field, table, _ = entry
    why = preset_problem(model_name, str(data[field]))
    if why is not None:
        raise ValueError(why)
    return {**table[data[field]], **data}


__all__ = ["INTERFACE_PRESETS", "SENSOR_PRESETS", "apply_preset", "preset_fillable",
           "preset_problem", "preset_values"]
