"""What a run ended in: its :class:`Status` (also each tick's) and its :class:`RunResult`.

Both are the runtime's view, from what the robot sensed; the simulator's truth is added
beside them by the wiring layer, never in here.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from runtime.impact import SpeedCap
from runtime.trace import SafetyStop, StateVisit, Trace


class Status(enum.Enum):
    """What one tick left the run in."""

    RUNNING = "running"
    """Still in a non-final state; call ``update`` again."""
    SUCCEEDED = "succeeded"
    """Entered a final state marked ``success``."""
    FAILED = "failed"
    """Entered a final state marked ``failure`` (a timeout or guard led there)."""
    ABORTED = "aborted"
    """A safety limit was passed; the robot was stopped."""
    PAUSED = "paused"
    """Entered the state named by ``stop_at`` (develop-one-step-at-a-time runs)."""


@dataclass(frozen=True)
class RunResult:
    """The outcome of a run, as the runtime saw it (no simulator truth in here)."""

    status: Status
    final_state: str | None
    reason: str
    states: tuple[StateVisit, ...]
    cycle_time_s: float
    peak_force_n: float
    peak_torque_nm: float
    abort: SafetyStop | None
    trace: Trace
    tick_s: np.ndarray | None = field(default=None, repr=False)
    estimates: dict[str, tuple[float, float]] = field(default_factory=dict)
    """Each estimator's final estimate and its std [m]."""
    peak_raw_force_n: float = 0.0
    """The largest unfiltered (per-tick) contact force [N]; ``peak_force_n`` is filtered."""
    peak_raw_torque_nm: float = 0.0
    stored: dict[str, float] = field(default_factory=dict)
    """Each stored value's last value (SI; NaN: never kept)."""
    tree: dict[str, Any] | None = None
    """A tree's run (``runtime.tree.TreeRouter.summary``): each element, its features, the
    label and the belief; None for a plain state machine."""
    speed_caps: tuple[SpeedCap, ...] = ()
    """The speeds the impact-speed cap lowered (runtime.impact), first of each."""

    @property
    def success(self) -> bool:
        return self.status is Status.SUCCEEDED

    def summary(self) -> dict[str, Any]:
        """The JSON summary (``assembly-run run --json``) without simulator truth."""
        out: dict[str, Any] = {
            "success": self.success,
            "status": self.status.value,
            "final_state": self.final_state,
            "reason": self.reason,
            "states": [v.to_json() for v in self.states],
            "cycle_time_s": round(self.cycle_time_s, 6),
            "peak_force_n": round(self.peak_force_n, 4),
            "peak_torque_nm": round(self.peak_torque_nm, 5),
            "peak_raw_force_n": round(self.peak_raw_force_n, 4),
            "peak_raw_torque_nm": round(self.peak_raw_torque_nm, 5),
        }
        if self.abort is not None:
            out["abort"] = self.abort.to_json()
        if self.stored:  # NaN (never kept) is null in JSON
            out["stored"] = {k: None if math.isnan(v) else round(v, 9)
                             for k, v in self.stored.items()}
        if self.tree is not None:
            out["tree"] = self.tree
        if self.speed_caps:
            out["speed_caps"] = [c.to_json() for c in self.speed_caps]
        return out
