"""runtime: executes a compiled task against anything that speaks the Robot protocol."""

from runtime.errors import ConditionError, SafetyAbort
from runtime.executor import Executor, RunOptions, RunResult, Status, run
from runtime.robot import Robot
from runtime.trace import StateVisit, Trace

__all__ = [
    "ConditionError",
    "Executor",
    "Robot",
    "RunOptions",
    "RunResult",
    "SafetyAbort",
    "StateVisit",
    "Status",
    "Trace",
    "run",
]
