"""runtime: executes a compiled task against anything that speaks the Robot protocol."""

from runtime.errors import ConditionError, SafetyAbort
from runtime.executor import Executor, Resume, RunOptions, RunResult, Status, run
from runtime.robot import Robot
from runtime.trace import StateVisit, Trace

__all__ = [
    "ConditionError",
    "Executor",
    "Resume",
    "Robot",
    "RunOptions",
    "RunResult",
    "SafetyAbort",
    "StateVisit",
    "Status",
    "Trace",
    "run",
]
