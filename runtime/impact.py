"""Impact-speed caps: no motion meets a contact faster than its impact allows.

ISO/TS 15066's transient-contact model (:mod:`dsl.transient_contact`): an arm whose
effective mass at the tool along the motion is ``m`` [kg] (``(u^T J M^-1 J^T u)^-1``, the
robot's :meth:`effective_mass_kg`) hitting a contact of stiffness ``k`` [N/m] (the robot's
``contact_stiffness_n_m``, measured for the scene) at speed ``v`` [m/s] peaks at
``F = v sqrt(m k)``. At each state's entry,
once (nothing here runs per tick), two speeds of a translation output are held to
``F_max / sqrt(m k)``, with ISO/TS 15066's two kinds of contact:

- a *move* at a velocity in a guarded motion (a state whose exits read a force): the
  speed at which it meets what it searches for. Its guard ends the motion at the contact:
  a *transient* contact, held to the task's limit for the unfiltered force (``limits
  raw_force``, twice the quasi-static one in the shipped tasks, as the standard allows;
  the quasi-static ``force`` where none is declared). A velocity with a learned approach
  profile enters at the profile's fast speed (runtime.profiles): that speed is the one
  capped, and the cap names the profile;
- a *force* loop's free-space speed ``kf |F_d|``: where the contact it presses on gives way
  (a latch's snap), the speed at which it meets the next one, and then it goes on pressing
  there: a *quasi-static* contact, held to ``limits force``. The gain ``kf`` is lowered.

The direction ``u`` and the ratio of the flange's speed to the output's come from the tick
itself (the executor's probe: the flange velocity that one output's velocity alone asks
for), so any chain is covered. ``docs/impact.md`` states the measured stiffness and what
the caps do on the shipped tasks.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from dsl.expression_tree import Call, Name, walk
from dsl.transient_contact import capped_speed_m_s, impact_force_n
from runtime.robot import Robot
from solver.compile import CompiledState, CompiledTask

FloatArray = NDArray[np.float64]
CapKind = Literal["move", "force"]

# Below this flange speed per unit output speed [-] an output does not move the flange
# (an output that only turns it): no impact to bound.
_MIN_SPEED_RATIO = 1e-6


@dataclass(frozen=True)
class SpeedCap:
    """One speed lowered: state, output, what was declared and what it became [m/s]."""

    state: str
    output: str
    kind: CapKind
    declared_m_s: float
    capped_m_s: float
    mass_kg: float
    stiffness_n_m: float
    force_limit_n: float
    profile: str | None = None
    """A move's learned approach profile (its model file, as written), when the speed is
    that profile's fast phase (runtime.profiles), not the declared velocity."""

    def text(self) -> str:
        what, limit = (("its approach speed", "transient (raw_force)") if self.kind == "move"
                       else ("its force loop's free-space speed", "quasi-static (force)"))
        whose = "" if self.profile is None else (
            f" (the fast phase of its profile \"{self.profile}\")")
        predicted = impact_force_n(self.declared_m_s, self.mass_kg, self.stiffness_n_m)
        return (f"state '{self.state}': {what} on {self.output}, "
                f"{self.declared_m_s * 1e3:.3g} mm/s{whose}, is capped to "
                f"{self.capped_m_s * 1e3:.3g} mm/s: effective mass {self.mass_kg:.2f} kg "
                f"along the motion, contact stiffness {self.stiffness_n_m:.3g} N/m, an impact "
                f"of {predicted:.0f} N predicted against the {self.force_limit_n:g} N "
                f"{limit} limit (F = v sqrt(m k))")

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "state": self.state, "output": self.output, "kind": self.kind,
            "declared_m_s": round(self.declared_m_s, 6),
            "capped_m_s": round(self.capped_m_s, 6),
            "mass_kg": round(self.mass_kg, 4), "stiffness_n_m": self.stiffness_n_m,
            "force_limit_n": self.force_limit_n}
        if self.profile is not None:
            out["profile"] = self.profile
        return out


def _reads_force(st: CompiledState, force_names: frozenset[str]) -> bool:
    """Whether a state's exits (transitions, fail_if) read a force signal."""
    exprs = (*(e for e, _ in st.transitions), *st.fail_if)
    return any((isinstance(n, Name) and n.id in force_names)
               or (isinstance(n, Call) and n.fn == "snap")
               for e in exprs for n in walk(e))


def cap_plan(compiled: CompiledTask) -> tuple[tuple[tuple[int, CapKind], ...], ...]:
    """Per state (by index): the translation outputs whose speed is capped, and how."""
    lengths = [i for i, angle in enumerate(compiled.output_is_angle) if not angle]
    force_names = frozenset(f"F{compiled.output_names[i]}" for i in lengths)
    plan: list[tuple[tuple[int, CapKind], ...]] = []
    for st in compiled.states:
        law = st.law
        guarded = _reads_force(st, force_names)
        rows: list[tuple[int, CapKind]] = []
        for i in lengths:
            if guarded and law.ff[i] != 0.0 and law.weight[i] > 0.0:
                rows.append((i, "move"))
            elif law.kf[i] > 0.0 and law.f_d[i] != 0.0 and law.weight[i] > 0.0:
                rows.append((i, "force"))
        plan.append(tuple(rows))
    return tuple(plan)


class ImpactCaps:
    """The caps of one run. ``flange_velocity(i)``: the flange's linear velocity [m/s, world]
    per 1 m/s of output ``i`` alone, at the current pose (the executor's probe)."""

    def __init__(self, compiled: CompiledTask, robot: Robot,
                 flange_velocity: Callable[[int], FloatArray]) -> None:
        self._names = compiled.output_names
        self._plan = cap_plan(compiled)
        self._robot = robot
        self._velocity = flange_velocity
        lim = compiled.task.robot.limits
        self.limit_n: dict[CapKind, float] = {
            "move": lim.raw_force_limit_n,
            "force": lim.max_force_n}
        """The force [N] each kind of cap keeps the predicted impact under."""
        self.stiffness_n_m = float(robot.contact_stiffness_n_m)
        self.applied: dict[tuple[str, str], SpeedCap] = {}
        """The first cap of each (state, output) in this run, for the summary."""

    @property
    def active(self) -> bool:
        """False where the scene's stiffness is not known: nothing is capped."""
        return math.isfinite(self.stiffness_n_m) and self.stiffness_n_m > 0.0

    def caps_for(self, st: CompiledState, ff: FloatArray, kf: FloatArray, f_d: FloatArray,
                 profiles: Mapping[int, str] | None = None) -> list[tuple[int, SpeedCap]]:
        """The caps ``st`` needs at the current pose, with the law ``ff``, ``kf``, ``f_d``;
        ``profiles``: the outputs (by place) whose ``ff`` is a profile's fast phase, each
        with its model file (:meth:`runtime.profiles.ProfileDriver.fast_now`)."""
        profiles = profiles or {}
        out: list[tuple[int, SpeedCap]] = []
        if not self.active:
            return out
        for i, kind in self._plan[st.index]:
            declared = abs(ff[i]) if kind == "move" else kf[i] * abs(f_d[i])
            v = self._velocity(i)
            ratio = float(np.linalg.norm(v))
            if ratio < _MIN_SPEED_RATIO:
                continue
            mass = self._robot.effective_mass_kg(v / ratio)
            if not math.isfinite(mass):
                continue
            force = self.limit_n[kind]
            limit = capped_speed_m_s(force, mass, self.stiffness_n_m) / ratio
            if declared > limit:
                out.append((i, SpeedCap(st.name, self._names[i], kind, declared, limit, mass,
                                        self.stiffness_n_m, force,
                                        profiles.get(i) if kind == "move" else None)))
        return out

    def apply(self, st: CompiledState, ff: FloatArray, kf: FloatArray, f_d: FloatArray,
              profiles: Mapping[int, str] | None = None) -> None:
        """Lower ``ff`` (a move) or ``kf`` (a force loop) in place where ``st`` needs it."""
        for i, cap in self.caps_for(st, ff, kf, f_d, profiles):
            if cap.kind == "move":
                ff[i] = math.copysign(cap.capped_m_s, ff[i])
            else:
                kf[i] = cap.capped_m_s / abs(f_d[i])
            self.applied.setdefault((cap.state, cap.output), cap)


__all__ = ["ImpactCaps", "SpeedCap", "cap_plan"]
