"""``explain``'s section on the learned approach profiles a task names (docs/approach.md).

One line per ``move OUT at V profile "FILE"``: the fast speed (and, beside it, the speed
the impact-speed cap lowers it to at home, of which ``check`` warns: docs/impact.md), the
edge where the search hands over to its own slow speed, and the contacts the model was
fitted on; or why the profile cannot be used (which ``check`` and ``run`` refuse with a
position).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from dsl import model as m
from learn.approach import load_profiles
from learn.errors import ModelError
from runtime.profiles import mismatch, profile_refs
from runtime.snap_models import model_path

if TYPE_CHECKING:
    from runtime.impact import SpeedCap


def _mm(value_m: float) -> str:
    return f"{value_m * 1e3:.2f} mm"


def profile_lines(task: m.Task, caps: Sequence[SpeedCap] = ()) -> list[str]:
    """The section's lines (none when the task names no profile); ``caps``: the speeds the
    impact-speed cap lowers at home (``snapfit.preflight``)."""
    capped = {(c.state, c.output): c for c in caps if c.profile is not None}
    refs = list(profile_refs(task))
    if not refs:
        return []
    lines = ["approach profiles (move ... profile, docs/approach.md)"]
    for ref in refs:
        written = ref.mode.profile
        assert written is not None
        head = f"  {ref.state} {ref.output} ({written}): "
        try:
            profiles = load_profiles(model_path(task, written))
        except ModelError as e:
            lines.append(head + f"cannot be used: {e.reason}")
            continue
        problem = mismatch(ref, written, profiles)
        if problem is not None:
            lines.append(head + f"cannot be used: {problem}")
            continue
        p = profiles[ref.state]
        slow = f"{_mm(abs(ref.mode.velocity_si))}/s"
        if not p.fast or abs(p.fast_speed) <= abs(ref.mode.velocity_si):
            lines.append(head + f"no fast phase; {slow} throughout")
            continue
        cap = capped.get((ref.state, ref.output))
        fast = f"{_mm(abs(p.fast_speed))}/s" + ("" if cap is None else (
            f" (capped to {_mm(cap.capped_m_s)}/s at home: see its warning)"))
        lines.append(head + f"{fast} until {ref.output} = "
                     f"{_mm(p.edge)}, then {slow}; contacts {_mm(p.contact_min)} .. "
                     f"{_mm(p.contact_max)} over {p.runs} runs")
    return [*lines, ""]


__all__ = ["profile_lines"]
