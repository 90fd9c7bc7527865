"""runtime: executes a compiled task against anything that speaks the Robot protocol."""

from runtime.errors import ConditionError
from runtime.executor import Executor, run
from runtime.robot import Robot
from runtime.run_options import Resume, RunOptions
from runtime.run_result import RunResult, Status
from runtime.trace import SafetyStop, StateVisit, Trace

__all__ = [
    "ConditionError",
    "Executor",
    "Resume",
    "Robot",
    "RunOptions",
    "RunResult",
    "SafetyStop",
    "StateVisit",
    "Status",
    "Trace",
    "run",
]
