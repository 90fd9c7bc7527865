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
from dataclasses import dataclass
from pathlib import Path

from dsl.errors import Diagnostic, SourcePos, TaskFileError
from dsl.model import Task
from runtime.profiles import load_speed_profiles, profile_refs
from runtime.snap_models import load_snap_models, model_path, model_refs
from snapfit.robot_file import robot_path
from snapfit.tree_wiring import observation_model, observations_path


@dataclass(frozen=True)
class NamedFile:
    """A file a task names by its path: ``what`` it is (``snap model``, ...), the path as
    ``written``, the ``path`` it is read from (a relative one from the task file's
    folder), and where the task names it (``pos``, ``key_path``; ``exact``: ``pos`` is the
    path's own token, not its block's)."""

    what: str
    written: str
    path: Path
    pos: SourcePos | None
    key_path: str
    exact: bool = True


def named_files(task: Task) -> list[NamedFile]:
    """Every file ``task`` names by its path, in a fixed order, resolved as ``run`` resolves
    them but none read: the snap models, the approach profiles, the tree's observation
    model, the arm file. (``fmt -o`` asks only where they are, never what is in them.)"""
    out = [NamedFile("snap model", ref.keyword.value, model_path(task, ref.keyword.value),
                     ref.keyword.pos, ref.key_path) for ref in model_refs(task)]
    for pref in profile_refs(task):
        written = pref.mode.profile
        assert written is not None
        out.append(NamedFile("approach model", written, model_path(task, written),
                             pref.mode.profile_pos or pref.mode.pos, pref.key_path))
    observations = observations_path(task)
    if observations is not None and task.tree is not None and task.tree.observations:
        out.append(NamedFile("observation model", task.tree.observations, observations,
                             task.tree.pos, "tree.observations", exact=False))
    if task.robot.mjcf is not None:
        out.append(NamedFile("arm file", task.robot.mjcf, robot_path(task), task.robot.pos,
                             "robot.mjcf", exact=False))
    return out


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


__all__ = ["NamedFile", "check_model_files", "named_files"]
