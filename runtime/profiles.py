"""Learned approach profiles: a guarded motion that is fast until the expected contact region.

``move y at -12 mm/s profile "models/approach.json"`` names an approach model file
(``learn/approach.py`` holds the format, docs/approach.md how ``assembly-run learn
approach`` makes one). Its profile for the state moves the output at the profile's fast
speed until the output passes the profile's ``edge`` (the expected contact region's edge
on the side the search comes from, with the stopping distance of the fast speed), then at
the state's own (slow) speed for the rest of the state. The hand-over happens once per
visit: once past the edge the search stays slow, even if force control pushes the output
back. The state's guards, transitions and timeout watch the whole time, fast phase
included: an early contact is caught at a speed whose impact the model bounds.

A relative path is taken from the task file's folder, as ``snap(model=...)`` is. Every
problem is a :class:`dsl.errors.TaskFileError` at the quoted path in the task file, so
``assembly-run check`` and ``run`` both report it with a position (exit 2), before any motion:

- the file is missing, unreadable, not JSON, or not a valid approach model;
- the model has no profile for the state, or its profile moves another output;
- the profile searches in the other direction than the state's velocity;
- the state's velocity reads a signal (a profile needs a fixed slow speed).

The runtime hunk is small on purpose: :class:`ProfileDriver` writes the fast or the slow
speed into the tick's feed-forward buffer (``ff``), where the state's velocity sits.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from dsl import model as m
from dsl.builder.caller import source_line
from dsl.control_modes import VelocityMode
from dsl.errors import Diagnostic, TaskFileError
from learn.approach import Profile, load_profiles
from learn.errors import ModelError
from runtime.snap_models import model_path


@dataclass(frozen=True)
class ProfileRef:
    """One ``profile "FILE"`` of a task: the state, the output, its constraint."""

    state: str
    output: str
    mode: VelocityMode

    @property
    def key_path(self) -> str:
        return f"states.{self.state}.constraints.{self.output}.profile"


@dataclass(frozen=True)
class SpeedProfile:
    """What the runtime needs of one profile: fast until ``edge``, then ``slow`` [SI]."""

    output: str
    fast: float  # signed, at least as fast as ``slow``
    slow: float  # the state's own velocity
    edge: float
    has_fast_phase: bool
    model: str = ""  # the approach model file, as the task writes it

    def passed(self, y: float) -> bool:
        """Whether ``y`` is at or past the edge, coming from where the search starts."""
        return y <= self.edge if self.slow < 0 else y >= self.edge


def profile_refs(task: m.Task) -> Iterator[ProfileRef]:
    """Every velocity constraint of the task that names a profile, in file order."""
    for name, st in task.states.items():
        for out, c in st.constraints.items():
            if isinstance(c, VelocityMode) and c.profile is not None:
                yield ProfileRef(name, out, c)


def mismatch(ref: ProfileRef, written: str, profiles: dict[str, Profile]) -> str | None:
    """What keeps the model's profile from driving ``ref``, or None."""
    p = profiles.get(ref.state)
    if p is None:
        return (f"approach model '{written}' has no profile for state '{ref.state}' (its "
                f"profiles: {', '.join(profiles) or 'none'}); learn one from a sweep of "
                "this task")
    if p.output != ref.output:
        return (f"approach model '{written}': the profile of '{ref.state}' moves "
                f"'{p.output}', not '{ref.output}'")
    if ref.mode.expr is not None:
        return (f"a profile needs a fixed speed: the velocity of '{ref.output}' in "
                f"'{ref.state}' reads a signal")
    if p.slow_speed * ref.mode.velocity_si <= 0.0:
        return (f"approach model '{written}': the profile of '{ref.state}' searches "
                f"'{p.output}' at {p.slow_speed * 1e3:+g} mm/s, the state at "
                f"{ref.mode.velocity_si * 1e3:+g} mm/s: not the same direction")
    return None


def load_speed_profiles(task: m.Task) -> dict[str, tuple[SpeedProfile, ...]]:
    """The speed profiles of each state that names one (key: the state), read and checked.

    Raises :class:`TaskFileError` with one positioned diagnostic per bad reference."""
    out: dict[str, list[SpeedProfile]] = {}
    problems: list[Diagnostic] = []
    files: dict[str, dict[str, Profile] | ModelError] = {}
    for ref in profile_refs(task):
        written = ref.mode.profile
        assert written is not None
        pos = ref.mode.profile_pos or ref.mode.pos
        if written not in files:
            try:
                files[written] = load_profiles(model_path(task, written))
            except ModelError as e:
                files[written] = e
        loaded = files[written]
        if isinstance(loaded, ModelError):
            problems.append(Diagnostic(
                f"approach model '{written}': {loaded.reason}", pos, ref.key_path,
                source_line=source_line(pos),
                hint=f"the file is {model_path(task, written)}; `assembly-run learn "
                     "approach` makes one (docs/approach.md)"))
            continue
        problem = mismatch(ref, written, loaded)
        if problem is not None:
            problems.append(Diagnostic(problem, pos, ref.key_path,
                                       source_line=source_line(pos)))
            continue
        p = loaded[ref.state]
        slow = ref.mode.velocity_si
        fast = slow if abs(p.fast_speed) < abs(slow) else p.fast_speed
        out.setdefault(ref.state, []).append(
            SpeedProfile(ref.output, fast, slow, p.edge, p.fast and fast != slow, written))
    if problems:
        raise TaskFileError(problems)
    return {k: tuple(v) for k, v in out.items()}


class ProfileDriver:
    """The profiles of one state, written into the tick's feed-forward velocities.

    ``y``: the outputs' values (the signal buffer's, updated by each tick), ``ff``: the
    tick's feed-forward buffer; ``index``: each output's place in both."""

    def __init__(self, profiles: tuple[SpeedProfile, ...], index: dict[str, int],
                 y: np.ndarray, ff: np.ndarray) -> None:
        self._profiles = [(p, index[p.output]) for p in profiles if p.has_fast_phase]
        self._y, self._ff = y, ff
        self._fast = [False] * len(self._profiles)

    def __bool__(self) -> bool:
        return bool(self._profiles)

    def enter(self) -> None:
        """On entering the state: fast unless the output already is past the edge."""
        for k, (p, i) in enumerate(self._profiles):
            self._fast[k] = not p.passed(self._y.item(i))
            self._ff[i] = p.fast if self._fast[k] else p.slow

    def update(self) -> None:
        """Every tick: hand over to the slow speed once the output has passed the edge."""
        for k, (p, i) in enumerate(self._profiles):
            if self._fast[k] and p.passed(self._y.item(i)):
                self._fast[k] = False
                self._ff[i] = p.slow

    @property
    def fast(self) -> bool:
        """Whether any profile of the state is in its fast phase."""
        return any(self._fast)

    def fast_now(self) -> dict[int, str]:
        """The outputs in their fast phase now: place in ``ff`` -> the model file."""
        return {i: p.model for k, (p, i) in enumerate(self._profiles) if self._fast[k]}

    def fast_phase_ff(self, ff: np.ndarray) -> tuple[np.ndarray, dict[int, str]]:
        """``ff`` (a state's law) as :meth:`enter` writes it where no output is past its
        edge yet: each fast phase's speed in its output's place (a copy); and those places,
        each with its model file. What ``check`` predicts the impact-speed cap of."""
        out = ff.copy()
        for p, i in self._profiles:
            out[i] = p.fast
        return out, {i: p.model for p, i in self._profiles}


__all__ = ["ProfileDriver", "ProfileRef", "SpeedProfile", "load_speed_profiles", "mismatch",
           "profile_refs"]
