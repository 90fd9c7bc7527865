"""Human text of a run and of a checked task (what the CLI prints)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from dsl.model import Task
from dsl.signal_typing import signal_dims
from dsl.units import dims_unit, parse_unit

if TYPE_CHECKING:  # the report formats a run; it needs no solver or simulator to load
    from snapfit.runner import RunReport


def _yes(v: object) -> str:
    return "yes" if v else "no"


def timeline_text(report: RunReport) -> str:
    """The state timeline (state, start, duration, what ended it) and the result."""
    r = report.result
    lines = [f"{'state':<22}{'start [s]':>10}{'dur [s]':>9}  exit"]
    for v in r.states:
        lines.append(f"{v.name:<22}{v.t_start_s:>10.3f}{v.t_end_s - v.t_start_s:>9.3f}  {v.exit}")
    if r.tree is not None:
        lines += ["", *tree_lines(r.tree)]
    verdict = "SUCCESS" if r.success else r.status.value.upper()
    lines.append("")
    lines.append(f"result: {verdict} in {r.cycle_time_s:.3f} s: {r.reason}")
    true_peak = report.sim_truth.get("peak_contact_force_n")
    point = report.sim_truth.get("peak_point_contact_force_n")
    true_text = "" if true_peak is None else (
        f"; the simulator's true net contact {true_peak:.2f} N"
        + ("" if point is None else f", one contact point at most {point:.2f} N"))
    lines.append(f"peak force {r.peak_force_n:.2f} N (unfiltered {r.peak_raw_force_n:.2f} N"
                 f"{true_text}), peak torque {r.peak_torque_nm:.3f} N m")
    for cap in r.speed_caps:  # the impact-speed caps (runtime.impact)
        lines.append(f"capped: {cap.text()}")
    for name, (value, std) in r.estimates.items():
        coord = report.task.estimators[name].coordinate
        lines.append(f"estimate {name}: {coord} {1000 * value:+.2f} mm, std {1000 * std:.2f} mm")
    if r.stored:  # stored values (store NAME = ...), in the unit of their signal
        sig = signal_dims(report.task)
        lines.append("stored: " + ", ".join(f"{name} {_stored(v, sig.get(name))}"
                                            for name, v in r.stored.items()))
    lines.append(f"sim truth: {truth_words(report.sim_truth)}")
    return "\n".join(lines)


def tree_lines(tree: dict[str, Any], n_belief: int = 3) -> list[str]:
    """Per element of a tree run: when it ran, what ended it, its label and the belief after.

    ``tree`` is the summary's ``tree`` (``runtime.tree``'s records). The label's trust is
    its ``label_trust`` (the probability that it is right; "-" for a label the node had no
    branch for); a label not planned for, or one whose trust was too low, is followed by
    the re-planning it caused. The belief shows its ``n_belief`` likeliest contact states.
    """
    lines = [f"{'element':<12}{'start [s]':>10}{'dur [s]':>9}  {'end':<10}{'label':<7}"
             f"{'trust':>6}  belief after (likeliest)"]
    for e in tree.get("elements", []):
        start, end = float(e["t_start_s"]), float(e["t_end_s"])
        belief = sorted(e.get("belief", {}).items(), key=lambda kv: (-kv[1], kv[0]))
        shown = ", ".join(f"{k} {v:.2f}" for k, v in belief[:n_belief])
        more = len(belief) - n_belief
        notes = [f"re-planned: {e['replan_reason']}"] if e.get("replanned") else []
        if e.get("goal_sensed"):
            notes.append("goal sensed")
        # A label the node had no branch for has no trust to speak of: its branch is missing.
        trust = f"{float(e['label_trust']):.2f}" if e.get("planned") else "-"
        lines.append(f"{e['element']:<12}{start:>10.3f}{end - start:>9.3f}  "
                     f"{e.get('element_end', ''):<10}{e.get('label', '-'):<7}"
                     f"{trust:>6}  {shown}"
                     + (f" (+{more})" if more > 0 else "")
                     + (f"  [{'; '.join(notes)}]" if notes else ""))
    if "failure" in tree:
        lines.append(f"tree failure: {tree['failure']}")
    return lines


def _stored(value: float, dims: tuple[int, int, int, int] | None) -> str:
    """A stored value to 4 significant digits in its readable unit."""
    if math.isnan(value):
        return "never kept"
    if dims is None:
        return f"{value:.4g}"
    # Rounded in the unit it is shown in: rounded in SI first, 0.001076 m read back as
    # 1.0759999999999998 mm.
    unit = dims_unit(dims)
    return f"{value / parse_unit(unit)[0]:.4g} {unit}".strip()


def truth_words(t: dict[str, object]) -> str:
    """The simulator's truth of a run in a few words, whichever scene it ran in."""
    if "contact_state" in t:  # peg_in_hole
        return f"contact state {t['contact_state']} ({t['contact_state_name']}), " \
               f"inserted {_yes(t.get('inserted'))}"
    z_u = t.get("z_u_true_m", 0.0)
    return (f"seated {_yes(t.get('seated'))}, snapped {_yes(t.get('snapped'))}, "
            f"z_u {1000 * float(z_u if isinstance(z_u, float | int) else 0.0):+.2f} mm")


def counted(n: int, noun: str, plural: str | None = None) -> str:
    """``n`` and ``noun``, the noun plural unless ``n`` is 1 ("1 state", "0 states")."""
    return f"{n} {noun if n == 1 else (plural or noun + 's')}"


def check_text(task: Task, source: str, n_warnings: int, n_notes: int = 0) -> str:
    """The short summary ``assembly-run check`` prints for a valid task (the notes counted
    where there are any: ``snapfit.model_notes``)."""
    n_coords = sum(len(c.feature_coords()) for c in task.chains.values())
    n_unc = sum(len(c.uncertainty_coords()) for c in task.chains.values())
    n_sampled = len(task.scene.uncertainties)
    # The elements and the tree where there are any: a peg task's run is theirs.
    sections = (f", {counted(len(task.elements), 'element')}" if task.elements else "") + (
        ", a tree" if task.tree is not None else "")
    return (f"{source}: ok: task '{task.task}', {counted(len(task.chains), 'chain')}, "
            f"{counted(n_coords, 'feature coordinate')}, "
            f"{counted(n_unc, 'uncertainty coordinate')}, "
            f"{counted(n_sampled, 'uncertainty', 'uncertainties')} sampled per seed, "
            f"{counted(len(task.outputs), 'output')}, {counted(len(task.states), 'state')} "
            f"(initial '{task.initial}', final {', '.join(task.final)}){sections}, "
            f"{counted(n_warnings, 'warning')}"
            + (f", {counted(n_notes, 'note')}" if n_notes else ""))
