"""The model files a task names, read and checked before anything runs.

A task may name three kinds of learned model file: the snap test of ``snap(model="...")``
(:mod:`runtime.snap_models`), the approach profile of a ``move ... profile "..."``
(:mod:`runtime.profiles`) and its tree's observation model (:mod:`snapfit.tree_wiring`).
``run`` reads them as it sets up, ``check`` through its preflight; :func:`check_model_files`
runs those very readers on a task built in Python (``snapfit.api.TaskBuilder.build``), so
a missing or unfit file is refused there, with ``run``'s messages and positions.
"""

from __future__ import annotations

from collections.abc import Callable

from dsl.errors import Diagnostic, TaskFileError
from dsl.model import Task
from runtime.profiles import load_speed_profiles
from runtime.snap_models import load_snap_models
from snapfit.tree_wiring import observation_model


def check_model_files(task: Task) -> None:
    """Raise one :class:`TaskFileError` with the problems of every model file ``task``
    names (snap models, approach profiles, the tree's observation model); else return."""
    readers: list[Callable[[], object]] = [
        lambda: load_snap_models(task, task.robot.control_period_s),
        lambda: load_speed_profiles(task),
    ]
    if task.tree is not None:
        readers.append(lambda: observation_model(task))
    problems: list[Diagnostic] = []
    for read in readers:
        try:
            read()
        except TaskFileError as e:
            problems += e.diagnostics
    if problems:
        raise TaskFileError(problems)


__all__ = ["check_model_files"]
