"""The learned snap models a task names, read and checked once, before the run.

``snap(model="models/snap.json")`` in a condition names a model file: the Gaussian of Fz and
Mpsi windows around true snaps and its chi-square threshold (``learn/snap_model.py`` holds
the format, docs/learning.md how ``assembly-run learn snap`` makes one). A relative path is
taken from the task file's folder, as ``robot.mjcf`` is. The file is data (versioned JSON,
never code); every problem with it is a :class:`dsl.errors.TaskFileError` at the quoted
path in the task file, so ``assembly-run check`` reports it with a position (exit 2):

- the file is missing, unreadable, not JSON, or not a valid snap model (another format or
  version, a NaN or infinity, ``mu``/``sigma`` that do not fit the window, a sigma that is
  not symmetric positive definite: ``learn.snap_model`` names the key path of each);
- a channel of the window is no force or moment signal of this task (the model's channels
  are trace columns, ``f_Fz`` is the signal ``Fz``);
- the window's sample spacing is not a whole number of the robot's control periods (the
  detector samples the signals every ``spacing / period`` ticks).

At run time the condition is a :class:`runtime.snap_model_detector.ModelSnapDetector` fed
from the signal buffer every tick.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from dsl.builder.caller import source_line
from dsl.errors import Diagnostic, TaskFileError
from dsl.expression_tree import Call, Expr, Keyword, walk
from dsl.file_paths import beside_task
from dsl.model import Task
from dsl.sampling import periods_words, spacing_words, whole_periods
from dsl.signal_typing import signal_dims, snap_model_path
from dsl.units import FORCE, TORQUE
from learn.errors import ModelError
from learn.snap_model import SnapModel
from runtime.signal_buffer import SignalBuffer
from runtime.snap_model_detector import ModelSnapDetector

# A trace column of the force or moment along an output is the signal's name after this.
CHANNEL_PREFIX = "f_"


@dataclass(frozen=True)
class ModelRef:
    """One ``snap(model="...")`` of a task: the keyword (its text and position) and where it
    stands (``states.push.until[0]``)."""

    keyword: Keyword
    key_path: str


def _keywords(e: Expr) -> Iterator[Keyword]:
    for node in walk(e):
        kw = snap_model_path(node) if isinstance(node, Call) else None
        if kw is not None:
            yield kw


def model_refs(task: Task) -> list[ModelRef]:
    """Every ``snap(model="...")`` in the task's transitions and guards, in file order."""
    out: list[ModelRef] = []
    for name, st in task.states.items():
        for i, tr in enumerate(st.transitions):
            out += [ModelRef(k, f"states.{name}.until[{i}]") for k in _keywords(tr.condition)]
        for i, cond in enumerate(st.fail_if):
            out += [ModelRef(k, f"states.{name}.fail_if[{i}]") for k in _keywords(cond)]
    return out


def model_path(task: Task, written: str) -> Path:
    """The model file ``written`` names: a relative path from the task file's folder."""
    return beside_task(written, task.pos.file if task.pos is not None else None)


def _fit_problem(model: SnapModel, task: Task, period_s: float) -> str | None:
    """What keeps ``model`` from running in ``task`` at ``period_s``, or None."""
    signals = signal_dims(task)
    for ch in model.layout.channels:
        name = ch.removeprefix(CHANNEL_PREFIX)
        if not ch.startswith(CHANNEL_PREFIX) or signals.get(name) not in (FORCE, TORQUE):
            forces = [n for n, d in signals.items() if d in (FORCE, TORQUE)]
            return (f"the model watches '{ch}', which is no force or moment of this task "
                    f"(its channels are trace columns f_<signal>; this task's are "
                    f"{', '.join(CHANNEL_PREFIX + n for n in forces)})")
    if whole_periods(model.layout.spacing_s, period_s) is None:
        return (f"the model's samples are {spacing_words(model.layout.spacing_s)} apart, not "
                f"{periods_words(period_s)}: learn it from runs at this period")
    return None


def load_snap_models(task: Task, period_s: float) -> dict[str, SnapModel]:
    """Each model file the task names (key: the path as written), read and checked.

    Raises :class:`TaskFileError` with one positioned diagnostic per bad reference."""
    models: dict[str, SnapModel] = {}
    problems: list[Diagnostic] = []
    for ref in model_refs(task):
        written = ref.keyword.value
        if written in models:
            continue
        path = model_path(task, written)
        try:
            model = SnapModel.load(path)
        except ModelError as e:
            problems.append(Diagnostic(
                f"snap model '{written}': {e.reason}", ref.keyword.pos, ref.key_path,
                source_line=source_line(ref.keyword.pos),
                hint=f"the file is {path}; `assembly-run learn snap` makes one "
                     "(docs/learning.md)"))
            continue
        problem = _fit_problem(model, task, period_s)
        if problem is not None:
            problems.append(Diagnostic(f"snap model '{written}': {problem}", ref.keyword.pos,
                                       ref.key_path, source_line=source_line(ref.keyword.pos)))
            continue
        models[written] = model
    if problems:
        raise TaskFileError(problems)
    return models


def model_detector(model: SnapModel, signals: SignalBuffer,
                   period_s: float) -> ModelSnapDetector:
    """The per-tick test of ``model`` over ``signals`` (checked by :func:`load_snap_models`)."""
    every = whole_periods(model.layout.spacing_s, period_s)
    assert every is not None, "load_snap_models refuses the spacing"
    sources = []
    for ch in model.layout.channels:
        kind, i = signals.index[ch.removeprefix(CHANNEL_PREFIX)]
        arr = signals.array(kind)
        sources.append(lambda arr=arr, i=i: arr.item(i))
    return ModelSnapDetector(sources, model.mu, model.sigma_inverse(), model.layout.weights(),
                             model.layout.samples, every,
                             model.c * model.c)


__all__ = ["ModelRef", "load_snap_models", "model_detector", "model_path", "model_refs"]
