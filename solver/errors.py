"""Errors of the solver: a task that compiles to an unsolvable or unsupported problem."""

from __future__ import annotations

from dsl.errors import SnapfitError


class SolverError(SnapfitError):
    """The task cannot be compiled or solved. ``problem`` names what, ``detail`` says why."""

    def __init__(self, problem: str, detail: str) -> None:
        self.problem = problem
        self.detail = detail
        super().__init__(f"{problem}: {detail}")
