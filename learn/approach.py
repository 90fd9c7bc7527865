"""Learn a faster approach: where guarded searches make contact, and how fast to get there.

Over several assemblies the contact point of each guarded search (the searched output's
value when its force guard fired, :mod:`learn.approach_data`) has a distribution. Outside
the expected contact region the search may move fast; inside it, it keeps its own slow
speed. The region's edge on the side the search comes from is

    edge = extreme + stopping distance(v_fast)

with ``extreme = max(mean + k_sigma * std, max)`` for a search moving to lower values (the
mirror for higher ones): k-sigma covers the spread, the run-to-run maximum the runs seen.
The fast speed is bounded by what the guard can stop in time and by the impact force:

    stopping distance d(v) = v * (T + W / 2 + t_det) + v^2 / (2 a_max)
    impact force      F(v) = v * sqrt(m_eff * k)      (dsl.transient_contact)

``T`` the control period, ``W / 2`` the moving-average filter's delay, ``t_det`` the guard's
detection time, ``a_max`` the arm's deceleration, ``m_eff`` the arm's effective mass at the
tool along the motion, ``k`` the contact stiffness. ``v_fast`` is the largest speed up to
``speed_factor * |v_slow|`` whose impact on a contact at the region's edge (an early
contact the region missed) stays under the task's force limit: ``F(v_fast) <= F_max``.

``k`` is measured from the training runs themselves: each slow search's first contact is a
press at the known slow speed ``v_s``, whose raw force step ``F_s`` gives
``k = (F_s / v_s)^2 / m_eff`` (the largest step seen is used, the stiffest contact).
The fast speed also stays under the run's own impact cap (:class:`RunCap`, as
runtime.impact caps a guarded move): ``F_raw / sqrt(m_eff k_max)``, ``k_max`` the
stiffest contact of the searches fitted (a contact the region missed may be any of the
scene's) and ``F_raw`` the task's limit for the unfiltered force (``limits raw_force``),
so that the run never lowers a fast speed the model holds.

The model is versioned JSON (``FORMAT``, ``VERSION``): the fitted numbers and their
provenance (sweep folder, seeds, the task's hash, the sweep's ``--param`` overrides).
:func:`load_model` refuses another
format or version, and a key that is none of :data:`MODEL_KEYS` (or, in ``settings``, of
:data:`SETTINGS_KEYS`; in a profile, of :class:`Profile`'s fields), as the observation
model refuses one: a misspelt key would otherwise be read as absent, silently.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from dsl.name_suggestions import did_you_mean, first_unknown_key
from dsl.transient_contact import capped_speed_m_s, impact_force_n, stiffness_from_impact
from dsl.versioned import VersionedFileError, read_versioned
from learn.approach_data import Contacts, SweepTask, extract_contacts
from learn.errors import ApproachModelError
from learn.provenance import record_problem, task_sha256

FORMAT = "snapfit-approach-model"
VERSION = 1


@dataclass(frozen=True)
class GuardTiming:
    """What the guard needs to stop a motion: the terms of the stopping distance."""

    control_period_s: float
    filter_window_s: float
    """The sensor's moving-average window: it delays a force step by half of it."""
    detection_s: float
    """From the filtered force's first rise to the threshold crossed."""
    max_decel_m_s2: float
    """The least deceleration the arm's velocity servos manage once the guard fired."""

    @property
    def delay_s(self) -> float:
        """Control period + filter delay (half the moving-average window) + detection [s]."""
        return self.control_period_s + self.filter_window_s / 2.0 + self.detection_s


def stopping_distance_m(v_m_s: float, timing: GuardTiming) -> float:
    """d(v) = v (T + W/2 + t_det) + v^2 / (2 a_max) [m], for a speed v [m/s]."""
    v = abs(v_m_s)
    return v * timing.delay_s + v * v / (2.0 * timing.max_decel_m_s2)


def fast_speed_m_s(v_slow_m_s: float, speed_factor: float, max_force_n: float,
                   m_eff_kg: float, k_n_m: float) -> float:
    """|v_fast| [m/s]: speed_factor * |v_slow|, lowered so that F(v_fast) <= max_force_n."""
    bound = capped_speed_m_s(max_force_n, m_eff_kg, k_n_m)
    return max(abs(v_slow_m_s), min(speed_factor * abs(v_slow_m_s), bound))


@dataclass(frozen=True)
class Profile:
    """The learned speed profile of one guarded search (SI units; signed speeds)."""

    state: str
    output: str
    guard: str
    runs: int
    contact_mean: float
    contact_std: float
    contact_min: float
    contact_max: float
    start_min: float
    start_max: float
    slow_speed: float
    fast_speed: float
    edge: float  # where the fast phase hands over to the slow search
    margin: float  # |edge - extreme contact|
    stopping_distance_m: float
    stiffness_n_m: float
    impact_force_at_fast_n: float
    # False when the search starts inside the region or within two stopping distances of
    # its edge (a fast phase would gain nothing)
    fast: bool


@dataclass(frozen=True)
class RunCap:
    """The impact cap a run applies to a guarded move (runtime.impact, docs/impact.md): the
    scene's stiffest contact [N/m] (the fit's stiffest measured: a contact the region missed
    may be any of them) held to the task's limit for the unfiltered force [N]."""

    stiffest_contact_n_m: float
    raw_force_limit_n: float

    def speed_m_s(self, m_eff_kg: float) -> float:
        """The fastest speed [m/s] the cap lets a move meet a contact at."""
        return capped_speed_m_s(self.raw_force_limit_n, m_eff_kg, self.stiffest_contact_n_m)


def fit_profile(c: Contacts, timing: GuardTiming, m_eff_kg: float, max_force_n: float,
                k_sigma: float, speed_factor: float, k_n_m: float,
                run_cap: RunCap | None = None) -> Profile:
    """The profile of one search from its contact points (at least two runs). ``k_n_m``
    [N/m]: the stiffness measured at this search's contact; ``run_cap``: the run's impact
    cap, which the fast speed stays under (:func:`learn_approach` gives it)."""
    pts = np.asarray(c.points)
    mean, std = float(pts.mean()), float(pts.std(ddof=1))
    v_slow = c.search.speed_m_s
    sign = 1.0 if v_slow > 0 else -1.0
    v_fast = fast_speed_m_s(v_slow, speed_factor, max_force_n, m_eff_kg, k_n_m)
    if run_cap is not None:  # never below the slow speed, as fast_speed_m_s
        v_fast = max(abs(v_slow), min(v_fast, run_cap.speed_m_s(m_eff_kg)))
    d_stop = stopping_distance_m(v_fast, timing)
    if sign < 0:  # moving to lower values: the region's upper edge is met first
        extreme = max(mean + k_sigma * std, float(pts.max()))
        edge = extreme + d_stop
        fast = bool(c.starts) and min(c.starts) - edge > 2.0 * d_stop
    else:
        extreme = min(mean - k_sigma * std, float(pts.min()))
        edge = extreme - d_stop
        fast = bool(c.starts) and edge - max(c.starts) > 2.0 * d_stop
    return Profile(
        state=c.search.state, output=c.search.output, guard=c.search.guard, runs=len(pts),
        contact_mean=mean, contact_std=std, contact_min=float(pts.min()),
        contact_max=float(pts.max()),
        start_min=min(c.starts) if c.starts else math.nan,
        start_max=max(c.starts) if c.starts else math.nan,
        slow_speed=v_slow, fast_speed=sign * v_fast, edge=edge,
        margin=abs(edge - extreme) + abs(extreme - (float(pts.max()) if sign < 0
                                                    else float(pts.min()))),
        stopping_distance_m=d_stop, stiffness_n_m=k_n_m,
        impact_force_at_fast_n=impact_force_n(v_fast, m_eff_kg, k_n_m), fast=fast)


MIN_CONTACTS = 2
"""A search is fitted from at least this many contacts (a spread needs two points)."""


def ended_on_guard(c: Contacts, runs: int) -> str:
    """How often ``c``'s guard ended its search, in words (``runs``: the runs read):
    ``Fz > 3 N ended it in 0 of 8 runs``."""
    return f"{c.search.guard} ended it in {len(c.points)} of {runs} runs"


@dataclass(frozen=True)
class ApproachFit:
    """What :func:`learn_approach` made of a sweep: the model (a JSON dict), the task the
    sweep ran, the searches it could not fit and the seeds it had no run of."""

    model: dict[str, Any]
    ran: SweepTask
    skipped: tuple[Contacts, ...]
    """The searches given no profile: fewer than :data:`MIN_CONTACTS` runs ended them on
    their guard."""
    unrun: tuple[int, ...]
    """The seeds of ``sweep.json`` with no run under ``runs/`` (not run yet, or moved out)."""


def learn_approach(sweep_dir: Path | str, m_eff_kg: float, k_sigma: float = 2.0,
                   speed_factor: float = 4.0, detection_s: float = 0.001,
                   max_decel_m_s2: float = 2.0,
                   searches: list[str] | None = None) -> ApproachFit:
    """Fit the sweep's guarded searches (those named, or all): the model as a JSON dict,
    with what the fit left out.

    ``searches`` names the states to fit: a pull test such as the e-stop task's ``lift``
    is a velocity move ending on a force too, but it starts in contact and is no approach.
    """
    root = Path(sweep_dir)
    ran, contacts, seeds = extract_contacts(root)
    task = ran.task
    if searches is not None:
        known = {c.search.state for c in contacts}
        unknown = [s for s in searches if s not in known]
        if unknown:
            guess = did_you_mean(unknown[0], sorted(known))
            raise ApproachModelError(root, f"--search {unknown[0]}{guess}: not a guarded "
                                           f"search of the task this sweep ran (its searches: "
                                           f"{', '.join(sorted(known))})")
        contacts = [c for c in contacts if c.search.state in searches]
    timing = GuardTiming(task.robot.control_period_s, task.scene.sensor.filter_window_s,
                         detection_s, max_decel_m_s2)
    max_force = task.robot.limits.max_force_n
    fitted = [c for c in contacts if len(c.points) >= MIN_CONTACTS]
    skipped = tuple(c for c in contacts if len(c.points) < MIN_CONTACTS)
    if not fitted:
        why = "; ".join(f"{c.search.state}: {ended_on_guard(c, len(seeds))}" for c in skipped)
        raise ApproachModelError(root, f"no guarded search made contact in {MIN_CONTACTS} or "
                                       f"more runs ({why})")
    # Each search's own contact (box top, a slot wall): its stiffest first contact seen.
    measured = [stiffness_from_impact(max(c.impacts), c.search.speed_m_s, m_eff_kg)
                if c.impacts else 0.0 for c in fitted]
    # And the run's cap, with the stiffest of them: with its own contact's alone, the fast
    # task's drop (the soft latch, 4.6e2 N/m) was fitted at 90 mm/s, which the run capped
    # to 42 (and check --strict of the task refused).
    cap = RunCap(max(measured), task.robot.limits.raw_force_limit_n)
    profiles = [fit_profile(c, timing, m_eff_kg, max_force, k_sigma, speed_factor, k, cap)
                for c, k in zip(fitted, measured, strict=True)]
    model = {
        "format": FORMAT, "version": VERSION,
        "task": task.task, "task_file": ran.text.file,
        "task_sha256": ran.sha256, "task_model_sha256": task_sha256(task),
        "sweep": os.path.abspath(root), "seeds": seeds,  # found again from any folder
        "params": ran.params,  # the runs' --param overrides, which the fit used
        "settings": {"searches": [c.search.state for c in contacts], "k_sigma": k_sigma,
                     "speed_factor": speed_factor,
                     "effective_mass_kg": m_eff_kg, "max_force_n": max_force,
                     **asdict(cap), **asdict(timing), "delay_s": timing.delay_s},
        "profiles": {p.state: asdict(p) for p in profiles},
    }
    return ApproachFit(model, ran, skipped, tuple(sorted(set(ran.seeds) - set(seeds))))


MODEL_KEYS = ("format", "version", "task", "task_file", "task_sha256", "task_model_sha256",
              "sweep", "seeds", "params", "settings", "profiles")
"""The keys of a model file, as :func:`learn_approach` writes them; no other is read
(``params``, the training sweep's ``--param`` overrides, is absent in older models: none)."""
SETTINGS_KEYS = ("searches", "k_sigma", "speed_factor", "effective_mass_kg", "max_force_n",
                 *(f.name for f in dataclasses.fields(RunCap)),
                 *(f.name for f in dataclasses.fields(GuardTiming)), "delay_s")
"""The keys of a model's ``settings``: what it was fitted with (the run's cap,
``stiffest_contact_n_m`` and ``raw_force_limit_n``, absent in older models), and the guard's
timing."""


def save_model(model: dict[str, Any], path: Path | str) -> None:
    Path(path).write_text(json.dumps(model, indent=2, sort_keys=False) + "\n",
                          encoding="utf-8")


def load_model(path: Path | str) -> dict[str, Any]:
    """A model written by :func:`save_model`; another format or version, or a key that
    is none of :data:`MODEL_KEYS` or :data:`SETTINGS_KEYS`, is refused."""
    try:
        model = read_versioned(path, FORMAT, VERSION, "an approach model",
                               "assembly-run learn approach")
    except VersionedFileError as e:
        raise ApproachModelError(path, e.reason) from None
    settings = model.get("settings", {})
    if not isinstance(settings, dict):
        raise ApproachModelError(path, "settings: must be an object (what the model was "
                                 f"fitted with: {', '.join(SETTINGS_KEYS)})")
    params = model.get("params", {})
    if not isinstance(params, dict) or not all(isinstance(v, str) for v in params.values()):
        raise ApproachModelError(path, "params: must be an object of name: value text (the "
                                 "training sweep's --param overrides; {} for none)")
    problem = (first_unknown_key(model, MODEL_KEYS, "", "an approach model")
               or first_unknown_key(settings, SETTINGS_KEYS, "settings", "the settings")
               or record_problem(model, ""))
    if problem is not None:
        raise ApproachModelError(path, problem)
    return model


def profiles_of(model: dict[str, Any]) -> list[Profile]:
    return [Profile(**p) for p in model["profiles"].values()]


# The field types of a Profile (annotations are strings here) and what a JSON value of one is.
_IS_A = {
    "str": lambda v: isinstance(v, str),
    "bool": lambda v: isinstance(v, bool),
    "int": lambda v: isinstance(v, int) and not isinstance(v, bool),
    "float": lambda v: isinstance(v, int | float) and not isinstance(v, bool),
}


MAX_FAST_SPEED_M_S = 5.0
"""The fastest fast phase a model file may hold [m/s]: above any arm's tool speed (the run's
impact cap and joint speed limit bound it further); 1e308 overflowed the cap's arithmetic."""


def _profile(state: str, data: Any) -> Profile:
    """One stored profile, its fields checked by type (a bad one is an error, not a crash)."""
    fields = {f.name: str(f.type) for f in dataclasses.fields(Profile)}
    where = f"profiles.{state}"
    if not isinstance(data, dict):
        raise ValueError(f"{where}: must be an object (the profile's {', '.join(fields)})")
    problem = first_unknown_key(data, list(fields), where, "a profile")
    if problem is not None:
        raise ValueError(problem)
    missing = next((name for name in fields if name not in data), None)
    if missing is not None:
        raise ValueError(f"{where}.{missing}: missing (`assembly-run learn approach` "
                         "writes it)")
    for name, kind in fields.items():
        if not _IS_A[kind](data[name]):
            raise ValueError(f"the profile of '{state}' has {name} = {data[name]!r}, "
                             f"not a {kind}")
    p = Profile(**data)
    if p.state != state:
        raise ValueError(f"the profile stored under '{state}' is that of '{p.state}'")
    floats = [n for n, kind in fields.items() if kind == "float"]
    bad = next((n for n in floats if not math.isfinite(getattr(p, n))), None)
    if bad is not None:  # 1e999 is read as inf: the cap's arithmetic overflowed
        raise ValueError(f"the profile of '{state}' has {bad} = {getattr(p, bad)}, not a "
                         "finite number")
    if abs(p.fast_speed) > MAX_FAST_SPEED_M_S:
        raise ValueError(f"the profile of '{state}' has fast_speed {p.fast_speed:g} m/s, "
                         f"beyond {MAX_FAST_SPEED_M_S:g} m/s (no arm's approach is that fast)")
    if p.fast_speed * p.slow_speed <= 0.0:
        raise ValueError(f"the profile of '{state}' has fast_speed {p.fast_speed * 1e3:+g} "
                         f"mm/s against slow_speed {p.slow_speed * 1e3:+g} mm/s: the fast "
                         "phase must move the way the search does")
    return p


def load_profiles(path: Path | str) -> dict[str, Profile]:
    """The profiles of a model file by state, checked (:class:`ApproachModelError` if not)."""
    model = load_model(path)
    stored = model.get("profiles")
    if not isinstance(stored, dict):
        raise ApproachModelError(path, "not an approach model: it has no 'profiles' table")
    try:
        return {state: _profile(state, data) for state, data in stored.items()}
    except ValueError as e:
        raise ApproachModelError(path, str(e)) from None


__all__ = [
    "FORMAT",
    "MIN_CONTACTS",
    "MODEL_KEYS",
    "SETTINGS_KEYS",
    "VERSION",
    "ApproachFit",
    "ApproachModelError",
    "GuardTiming",
    "Profile",
    "ended_on_guard",
    "fast_speed_m_s",
    "fit_profile",
    "learn_approach",
    "load_model",
    "load_profiles",
    "profiles_of",
    "save_model",
    "stopping_distance_m",
]
