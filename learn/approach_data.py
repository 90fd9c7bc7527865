"""Where each guarded search of a sweep made contact: read from summaries and traces.

A *guarded search* is a state that moves one output at a constant velocity and leaves on a
force condition (``move z at -15 mm/s ... until Fz > 3 N -> ...``). In a run that ended
the search on that force condition, the *contact point* is the searched output's value at
the tick the guard fired (the first trace row at or after the state's end time); the
press stiffness is the slope of the guard's filtered force over the output in the
search's last samples, where the tool presses into the contact at constant speed.

Offline: the sweep folder is data (``sweep.json``, ``runs/<seed>/summary.json`` and
``trace.csv``); nothing is simulated here.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from dsl import model as m
from dsl.control_modes import VelocityMode
from dsl.embedded import EmbeddedTask
from dsl.expression_tree import Compare, Name, Neg, Num
from dsl.key_paths import key_path
from dsl.params import ParamError
from learn.errors import ApproachDataError, SweepManifestError
from learn.sweep_manifest import MANIFEST, read_manifest
from learn.traces import load_sweep

FORCE_SIGNALS = ("Fx", "Fy", "Fz", "Mphi", "Mtheta", "Mpsi")
# First contact shows as a step in the raw (unfiltered) wrist force: above this departure
# from the state's baseline [N] (the noise is 0.05 N), its peak within this many ticks.
IMPACT_ONSET_N = 1.0
IMPACT_WINDOW_TICKS = 5
# The searched output's axis in the raw wrench (world axes): the slot axes are the world's
# up to the box's yaw (a few degrees), which changes the component by under 0.1 %.
_RAW_AXIS = {"x": "wrench_raw_fx", "y": "wrench_raw_fy", "z": "wrench_raw_fz"}


@dataclass(frozen=True)
class Search:
    """A guarded search of a task: its state, the output it moves and at what speed."""

    state: str
    output: str
    speed_m_s: float  # signed, in the output's units per second (SI)
    guard: str  # the text of the force condition that ends it
    signal: str  # the force signal the guard reads
    threshold: float  # the guard's force threshold [N or N m]


@dataclass
class Contacts:
    """The contact points of one search over a sweep's runs."""

    search: Search
    seeds: list[int] = field(default_factory=list)
    points: list[float] = field(default_factory=list)  # output value at the guard [SI]
    impacts: list[float] = field(default_factory=list)  # raw force step at contact [N]
    starts: list[float] = field(default_factory=list)  # output value on entering [SI]


@dataclass(frozen=True)
class SweepTask:
    """The task a sweep's runs ran: its kept text, the sweep's ``--param`` overrides
    (name -> value text, as ``sweep.json`` keeps them), the task read with them, and the
    seeds the sweep was asked to run."""

    text: EmbeddedTask
    params: dict[str, str]
    task: m.Task
    seeds: tuple[int, ...] = ()
    sha256: str = ""
    """Of the text (:attr:`learn.sweep_manifest.Manifest.source_sha256`)."""

    def reads_as(self, task: m.Task) -> bool:
        """Whether ``task`` (a task file read without overrides, as ``--task`` is) is the
        text the sweep ran: compared as loaded tasks, so comments and layout do not count
        (a source position is no part of a task's ``==``); with the sweep's overrides, the
        text read without them (the file as written, before its ``--param``)."""
        declared = self.task if not self.params else self.text.load()[0]
        return task == declared


def sweep_task(sweep_dir: Path) -> SweepTask:
    """The task the sweep's runs ran, from its ``sweep.json`` read by the one reader of it
    (:func:`learn.sweep_manifest.read_manifest`, as ``sweep --resume`` reads it: the same
    refusals in the same words; a refusal of the text is placed at the key ``source``, the
    file it was read from may be fine), its ``--param`` overrides applied: a speed or a force
    limit the runs were given is the one a fit of them must use, not the text's declared
    one. An override the task refuses (a hand edit) names ``sweep.json``'s key, as
    ``sweep --resume`` does."""
    try:
        manifest = read_manifest(sweep_dir)
    except SweepManifestError as e:
        raise ApproachDataError(e.path, e.reason) from None
    where = sweep_dir / MANIFEST
    text, params = manifest.task_text(where), dict(manifest.params)
    try:
        task = text.load(params)[0]
    except ParamError as e:
        raise ApproachDataError(where, f"{key_path('params', e.name)}: {e.reason} (the "
                                       "manifest keeps the sweep's --param overrides)") from None
    return SweepTask(text, params, task, manifest.seeds, manifest.source_sha256)


def _guard_of(t: m.Transition) -> tuple[str, float] | None:
    """(signal, |threshold|) of ``SIGNAL > X`` / ``SIGNAL < X``; None for other conditions."""
    c = t.condition
    if not (isinstance(c, Compare) and c.op in ("<", ">", "<=", ">=")
            and isinstance(c.left, Name) and c.left.id in FORCE_SIGNALS):
        return None
    right = c.right.operand if isinstance(c.right, Neg) else c.right  # Fz < -5 N
    return (c.left.id, abs(right.value_si)) if isinstance(right, Num) else None


def searches_of(task: m.Task) -> list[Search]:
    """The task's guarded searches, in state order."""
    found: list[Search] = []
    for name, s in task.states.items():
        moving = [(o, c) for o, c in s.constraints.items() if isinstance(c, VelocityMode)]
        if len(moving) != 1:
            continue
        for t in s.transitions:
            guard = _guard_of(t)
            if guard is not None:
                out, c = moving[0]
                assert isinstance(c, VelocityMode)
                found.append(Search(name, out, c.velocity_si, t.condition.to_text(),
                                    guard[0], guard[1]))
                break
    return found


def impact_force(raw: np.ndarray, window: int = IMPACT_WINDOW_TICKS) -> float | None:
    """The raw force step at first contact along the search [N], or None if none is seen.

    ``raw``: the unfiltered wrist force along the searched axis over the state. Its
    baseline (friction of a slide, the held contact force) is the median of the state's
    first half; the impact is the largest departure from it in the ``window`` ticks from
    the first tick that departs by more than ``IMPACT_ONSET_N``.
    """
    base = float(np.median(raw[: max(1, len(raw) // 2)]))
    dev = np.abs(raw - base)
    onset = np.flatnonzero(dev > IMPACT_ONSET_N)
    if onset.size == 0:
        return None
    i = int(onset[0])
    return float(dev[i:i + window].max())


def extract_contacts(sweep_dir: Path | str) -> tuple[SweepTask, list[Contacts], list[int]]:
    """The sweep's task (:func:`sweep_task`), each search's contact points, and the seeds
    read (sorted)."""
    root = Path(sweep_dir)
    ran = sweep_task(root)
    task = ran.task
    searches = searches_of(task)
    if not searches:
        raise ApproachDataError(root, "the sweep's task has no guarded search "
                                      "(a velocity move that ends on a force condition)")
    contacts = {s.state: Contacts(s) for s in searches}
    # The columns the contacts are read from: each search's output, its raw force axis.
    channels = tuple(dict.fromkeys(
        [f"y_{s.output}" for s in searches]
        + [_RAW_AXIS[s.output] for s in searches if s.output in _RAW_AXIS]))
    seeds: list[int] = []
    # learn.traces reads the run folders as learn snap does, in its words: a sweep without
    # a trace in any run, a run with a trace but no summary (one a killed sweep did not
    # finish: finish it with --resume), any defect of a file (naming it, and the key, or
    # the column and line); a seed folder holding none of a run's files is skipped.
    for rt in load_sweep(root, channels):
        trace = dict(zip(channels, rt.channels, strict=True))
        time_s = rt.time_s
        seeds.append(rt.seed)
        for st in rt.summary.get("states", []):
            c = contacts.get(st.get("name", ""))
            if c is None or st.get("exit") != c.search.guard:
                continue  # not a search, or it ended otherwise (timeout, position, fail)
            t_end = float(st["t_end_s"])
            i = int(np.searchsorted(time_s, t_end - 1e-9))
            i = min(i, len(time_s) - 1)
            c.seeds.append(rt.seed)
            y = trace[f"y_{c.search.output}"]
            c.points.append(float(y[i]))
            c.starts.append(float(y[int(np.searchsorted(time_s,
                                                        float(st["t_start_s"]) - 1e-9))]))
            in_state = (time_s >= float(st["t_start_s"])) & (time_s <= t_end)
            axis = _RAW_AXIS.get(c.search.output)
            if axis is not None:
                f = impact_force(trace[axis][in_state])
                if f is not None:
                    c.impacts.append(f)
    return ran, [contacts[s.state] for s in searches], sorted(seeds)


__all__ = [
    "ApproachDataError",
    "Contacts",
    "Search",
    "SweepTask",
    "extract_contacts",
    "impact_force",
    "searches_of",
    "sweep_task",
]
