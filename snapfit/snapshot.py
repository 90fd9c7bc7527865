"""Snapshots: where a ``run --until STATE`` stopped, so ``run --from SNAPSHOT`` goes on.

A snapshot is JSON data (never pickle): the run's seed (so the resumed episode samples the
same truth), the state that was entered, the visits before it and the peaks so far, the
robot's full simulator state (``MujocoRobot.save_state``), the hash of the task file it
was taken with and the ``--param`` overrides it ran with. The task file may change between
the two runs: that is the point (add the next state, try only that), so a changed file, or
other ``--param`` overrides, are reported, not refused; a snapshot whose state the task no
longer has is refused.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from dsl.errors import Diagnostic, TaskFileError
from dsl.model import Task
from dsl.versioned import VersionedFileError, read_versioned
from runtime.run_options import Resume
from runtime.run_result import RunResult
from runtime.trace import StateVisit

FORMAT = "snapfit-snapshot"
VERSION = 1


def file_sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@dataclass(frozen=True)
class Snapshot:
    """The data of a snapshot file."""

    task: str
    source_sha256: str
    seed: int
    state: str
    time_s: float
    visits: tuple[StateVisit, ...]
    peak_force_n: float
    peak_torque_nm: float
    robot: dict[str, Any]
    estimates: dict[str, tuple[float, float]] = field(default_factory=dict)
    """Each estimator's estimate and std [m] at the pause (absent in older snapshots)."""
    peak_raw_force_n: float = 0.0
    peak_raw_torque_nm: float = 0.0
    source_file: str = ""
    """The task file it was taken with, absolute ("" in older snapshots)."""
    params: dict[str, str] | None = None
    """The ``--param`` overrides the paused run was given, name -> value as typed; None in
    older snapshots, which did not record them."""

    def to_json(self) -> dict[str, Any]:
        return {
            "format": FORMAT, "version": VERSION, "task": self.task,
            "source_sha256": self.source_sha256, "seed": self.seed, "state": self.state,
            "time_s": self.time_s, "visits": [v.to_json() for v in self.visits],
            "peak_force_n": self.peak_force_n, "peak_torque_nm": self.peak_torque_nm,
            "robot": self.robot,
            "estimates": {n: {"value_m": v, "std_m": sd} for n, (v, sd) in self.estimates.items()},
            "peak_raw_force_n": self.peak_raw_force_n,
            "peak_raw_torque_nm": self.peak_raw_torque_nm,
            "source_file": self.source_file,
            "params": dict(self.params or {}),
        }

    def resume(self) -> Resume:
        return Resume(state=self.state, visits=self.visits, peak_force_n=self.peak_force_n,
                      peak_torque_nm=self.peak_torque_nm, estimates=dict(self.estimates),
                      peak_raw_force_n=self.peak_raw_force_n,
                      peak_raw_torque_nm=self.peak_raw_torque_nm)


def take(result: RunResult, task: Task, source: Path, seed: int,
         robot_state: dict[str, Any], params: Mapping[str, str] | None = None) -> Snapshot:
    """The snapshot of a run that paused on entering a state (``params``: its ``--param``
    overrides)."""
    paused = result.states[-1]
    return Snapshot(task=task.task, source_sha256=file_sha256(source), seed=seed,
                    state=paused.name, time_s=paused.t_start_s, visits=result.states[:-1],
                    peak_force_n=result.peak_force_n, peak_torque_nm=result.peak_torque_nm,
                    robot=robot_state, estimates=dict(result.estimates),
                    peak_raw_force_n=result.peak_raw_force_n,
                    peak_raw_torque_nm=result.peak_raw_torque_nm,
                    source_file=str(source.absolute()), params=dict(params or {}))


def save(snapshot: Snapshot, path: Path) -> Path:
    """Write ``path``; never overwrite an existing file."""
    with path.open("x", encoding="utf-8") as fh:
        json.dump(snapshot.to_json(), fh)
        fh.write("\n")
    return path


# What --from takes, for every refusal of the file given to it.
_WHAT = "--from takes the snapshot.json that `run FILE --until STATE` saves in its run folder"


def _bad(path: Path, message: str) -> TaskFileError:
    return TaskFileError([Diagnostic(message, None, "", source_line="", hint=_WHAT)])


def load(path: Path, task: Task) -> Snapshot:
    """Read a snapshot for ``task``; a wrong or foreign file is a clear error (exit 2)."""
    try:
        data = read_versioned(path, FORMAT, VERSION, "a snapfit snapshot")
    except VersionedFileError as e:
        if Path(path).suffix in (".task", ".yaml", ".yml"):  # the arguments swapped
            raise _bad(path, f"{path} is a task file, not a snapfit snapshot") from None
        raise _bad(path, f"{path}: {e.reason}") from None
    if data.get("task") != task.task:
        raise _bad(path, f"snapshot {path} is of task '{data.get('task')}', not '{task.task}'")
    states = list(task.states) + list(task.final)
    if data.get("state") not in states:
        raise _bad(path, f"snapshot {path} stopped entering state '{data.get('state')}', "
                   f"which the task no longer has; states are {', '.join(states)}")
    try:
        visits = tuple(StateVisit(str(v["name"]), float(v["t_start_s"]), float(v["t_end_s"]),
                                  str(v["exit"])) for v in data["visits"])
        seed = int(data["seed"])
        raw_estimates = data.get("estimates", {})
        if not isinstance(raw_estimates, dict):
            raise TypeError("estimates is not a JSON object")
        estimates = {str(n): (float(e["value_m"]), float(e["std_m"]))
                     for n, e in raw_estimates.items()}
        raw_params = data.get("params")
        if raw_params is not None and (not isinstance(raw_params, dict) or not all(
                isinstance(v, str) for v in raw_params.values())):
            raise TypeError("params is not a JSON object of strings")
        if seed < 0 or not isinstance(data["robot"], dict):
            raise ValueError("bad seed or robot state")
        return Snapshot(task=data["task"], source_sha256=str(data["source_sha256"]), seed=seed,
                        state=data["state"], time_s=float(data["time_s"]), visits=visits,
                        peak_force_n=float(data["peak_force_n"]),
                        peak_torque_nm=float(data["peak_torque_nm"]), robot=data["robot"],
                        estimates=estimates,
                        # Snapshots from before the raw peaks were kept have none.
                        peak_raw_force_n=float(data.get("peak_raw_force_n", 0.0)),
                        peak_raw_torque_nm=float(data.get("peak_raw_torque_nm", 0.0)),
                        source_file=str(data.get("source_file", "")),
                        params=None if raw_params is None else
                        {str(n): v for n, v in raw_params.items()})
    except (KeyError, TypeError, ValueError) as e:
        raise _bad(path, f"snapshot {path} is damaged ({type(e).__name__}: {e}); take a new "
                   "one with --until") from e
