"""Build a task in Python, run it in simulation, save it as a task file.

The library API builds the same frozen :class:`dsl.model.Task` a task file loads into,
from objects rather than text: quantities with units (``5 * mm``), signals whose
comparisons are conditions (``Fz > 10 * N``), and a builder that reads like the task
(frames, a chain, outputs, states with their constraints and exits). See ``docs/api.md``
for the whole e-stop task built this way.

Errors name the user's line: every builder call records where it was made, and
``TaskBuilder.build()`` raises one :class:`~dsl.errors.TaskFileError` with every error,
each at the line of the call at fault.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from pathlib import Path

import dsl
from dsl.builder.caller import caller_pos
from dsl.builder.estimators import kalman
from dsl.builder.parts import (
    constant,
    estop_box,
    fixed,
    ft_sensor,
    gains,
    limits,
    normal,
    rotate_zyx,
    scene,
    translate,
    uniform,
    ur5e,
)
from dsl.builder.quantities import (
    DimensionError,
    N,
    Nm,
    Quantity,
    RangeError,
    Unit,
    deg,
    deg_s,
    m,
    m_s,
    mm,
    mm_s,
    ms,
    rad,
    rad_s,
    s,
)
from dsl.builder.signal_objects import (
    Condition,
    F,
    Fx,
    Fy,
    Fz,
    M,
    Mphi,
    Mpsi,
    Mtheta,
    Signal,
    entries,
    error,
    maximum,
    minimum,
    rate,
    signal,
    snap,
    stalled,
    time_in_state,
    travel,
)
from dsl.builder.state import FinalState, StateBuilder
from dsl.builder.task import ChainBuilder
from dsl.builder.task import TaskBuilder as _TaskBuilder
from dsl.file_paths import beside_task
from dsl.model import Task
from dsl.trees import TaskTree
from runtime.run_options import RunOptions
from snapfit.episode import resolved
from snapfit.errors import UsageError
from snapfit.model_files import check_model_files, named_files
from snapfit.report import timeline_text
from snapfit.runner import RunReport, compile_for_scene, run_episode, run_folder, write_outputs

# Task-file syntax by extension, and the dsl function that writes it.
WRITERS: dict[str, Callable[[Task], str]] = {".yaml": dsl.write_yaml, ".yml": dsl.write_yaml,
                                             ".task": dsl.write_task}


class TaskBuilder(_TaskBuilder):
    """A task built in code (:class:`dsl.builder.task.TaskBuilder`), whose ``build()``
    also refuses what ``check`` and ``run`` of a task file refuse beyond the text: the
    scene's checks (an unknown scene parameter or uncertainty, a slot out of range), an arm
    file that does not load, and the model files the task names (snap models, approach
    profiles, the tree's observation model), each a TaskFileError at the call at fault."""

    def _check_runnable(self, task: Task) -> None:
        resolved(task)  # the scene's checks, the arm file read
        check_model_files(task)


class SaveError(UsageError):
    """A task could not be saved: unknown extension, or the file exists."""


class SaveWarning(UserWarning):
    """A saved task names a file by a relative path that is not beside the saved file
    (it is read from there): :func:`save` wrote it all the same."""


def _task(task: Task | TaskBuilder) -> Task:
    return task.build() if isinstance(task, TaskBuilder) else task


def run(task: Task | TaskBuilder, seed: int = 0, out: str | Path | None = None) -> RunReport:
    """Run ``task`` once in the simulated e-stop cell: what ``assembly-run run`` does.

    ``seed`` draws the scene's uncertainties and the sensor noise. With ``out``, the trace,
    ``summary.json`` and the plot are written into a new folder under ``out``
    (``report.out_dir``). ``report.summary()`` is the CLI's JSON summary and
    ``timeline_text(report)`` its text. Raises TaskFileError for an invalid task.
    """
    source = caller_pos()
    model = _task(task)
    dsl.check(model)
    report = run_episode(compile_for_scene(model), seed, RunOptions())
    if out is not None:
        where = f"{source.file}:{source.line}" if source is not None else "<python>"
        write_outputs(report, run_folder(Path(out), model, seed), where)
    return report


def save(task: Task | TaskBuilder, path: str | Path) -> Path:
    """Write ``task`` as a task file: ``.yaml``/``.yml`` or ``.task``, by extension.

    Never overwrites: an existing ``path`` is a SaveError. Returns the path written. The
    paths the task names (snap and approach models, the observation model, an arm file)
    are written as given, and a relative one is read from the saved file's folder: a
    Python warning names each that is found from where the task was built but not beside
    the saved file (as ``fmt -o`` warns).
    """
    target = Path(path)
    writer = WRITERS.get(target.suffix)
    if writer is None:
        raise SaveError(f"cannot save '{target}': the extension must be one of "
                        f"{', '.join(WRITERS)}")
    model = _task(task)
    text = writer(model)
    try:
        with target.open("x", encoding="utf-8") as f:
            f.write(text)
    except FileExistsError as e:
        raise SaveError(f"'{target}' exists; save() never overwrites a file") from e
    for named in named_files(model):
        there = beside_task(named.written, str(target.absolute()))
        if named.path.exists() and not there.exists():
            warnings.warn(f"{target}: {named.what} '{named.written}' is read from the saved "
                          f"file's folder, as {there}, where there is no such file (it is "
                          f"{named.path}): copy it there, or give an absolute path",
                          SaveWarning, stacklevel=2)
    return target


__all__ = [
    "ChainBuilder",
    "Condition",
    "DimensionError",
    "F",
    "FinalState",
    "Fx",
    "Fy",
    "Fz",
    "M",
    "Mphi",
    "Mpsi",
    "Mtheta",
    "N",
    "Nm",
    "Quantity",
    "RangeError",
    "RunReport",
    "SaveError",
    "SaveWarning",
    "Signal",
    "StateBuilder",
    "TaskBuilder",
    "TaskTree",
    "Unit",
    "constant",
    "deg",
    "deg_s",
    "entries",
    "error",
    "estop_box",
    "fixed",
    "ft_sensor",
    "gains",
    "kalman",
    "limits",
    "m",
    "m_s",
    "maximum",
    "minimum",
    "mm",
    "mm_s",
    "ms",
    "normal",
    "rad",
    "rad_s",
    "rate",
    "rotate_zyx",
    "run",
    "s",
    "save",
    "scene",
    "signal",
    "snap",
    "stalled",
    "time_in_state",
    "timeline_text",
    "translate",
    "travel",
    "uniform",
    "ur5e",
]
