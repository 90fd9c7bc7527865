"""solver: the task model compiled to numeric functions (CasADi chains, the fused tick)."""

from solver.chain import ChainExpr, build_chain, chain_functions
from solver.compile import CompiledState, CompiledTask, StateLaw, compile_task
from solver.controller import TickProblem, build_tick
from solver.errors import SolverError

__all__ = [
    "ChainExpr",
    "CompiledState",
    "CompiledTask",
    "SolverError",
    "StateLaw",
    "TickProblem",
    "build_chain",
    "build_tick",
    "chain_functions",
    "compile_task",
]
