"""What a run's ``summary.json`` must hold for the tools that read sweeps back (``compare``,
``learn snap``, ``learn approach``, a sweep's report on ``--resume``): the one check of its
shape, so that a damaged or hand-edited summary is refused with the key at fault instead
of failing deep in a reader (a list where a table is, a peak that is null)."""

from __future__ import annotations

import math
from typing import Any

_NUMBERS = ("cycle_time_s", "peak_force_n")
_STATE_NUMBERS = ("t_start_s", "t_end_s")
_TRUTH_NUMBERS = ("peak_contact_force_n", "peak_point_contact_force_n", "snap_time_s")


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and \
        math.isfinite(value)


def summary_problem(data: Any, verdict: bool = True) -> str | None:
    """Why ``data`` (a parsed summary.json) is not a run's summary, in words naming the
    key; None when it is. Always: the seed, and the state visits (each a name, finite times
    and the exit's text) and the truth's numbers (the true peaks, the snap time: finite or
    null) where given; with ``verdict`` (a report, a comparison) the verdict, the truth,
    the visits, the cycle time and the peaks are required."""
    if not isinstance(data, dict):
        return f"not a run summary: a {type(data).__name__}, not a JSON object"
    if not isinstance(data.get("seed"), int) or isinstance(data.get("seed"), bool):
        return "seed: not a whole number"
    if verdict:
        if not isinstance(data.get("success"), bool):
            return "success: not true or false"
        for key in _NUMBERS:
            if not _number(data.get(key)) or data[key] < 0:
                return f"{key}: not a finite number >= 0 (got {data.get(key)!r})"
        if "peak_torque_nm" in data and not _number(data["peak_torque_nm"]):
            return f"peak_torque_nm: not a finite number (got {data['peak_torque_nm']!r})"
    truth = data.get("sim_truth", {} if not verdict else None)
    if not isinstance(truth, dict):
        return "sim_truth: not a JSON object"
    if verdict and not isinstance(truth.get("goal_reached"), bool):
        return "sim_truth.goal_reached: not true or false"
    for key in _TRUTH_NUMBERS:  # null: a run that measured none (no snap, no contact)
        if truth.get(key) is not None and not _number(truth[key]):
            return f"sim_truth.{key}: not a finite number or null (got {truth[key]!r})"
    states = data.get("states", None if verdict else [])
    if not isinstance(states, list):
        return "states: not a list"
    for i, st in enumerate(states):
        if not isinstance(st, dict) or not isinstance(st.get("name"), str):
            return f"states[{i}]: not a state visit with a name"
        for key in _STATE_NUMBERS:
            if not _number(st.get(key)):
                return f"states[{i}].{key}: not a finite number (got {st.get(key)!r})"
        if not isinstance(st.get("exit"), str):
            return f"states[{i}].exit: not a text (got {st.get('exit')!r})"
    return None


__all__ = ["summary_problem"]
