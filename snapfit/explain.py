"""``assembly-run explain``: a task file in words, for the operator who reads it.

Four parts: the kinematic chains (frames ``o1 -> f1 -> f2 -> o2``, each link's transforms,
which coordinates are feature and which uncertain), each state's constraint table (output,
mode, setpoint and gain with units; a gain taken from ``defaults`` says so), the
transition graph (every exit with its condition, timeouts and failure edges), and the
warnings with their positions. Only :func:`explain_text` formats; nothing here decides.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from dsl import control_modes as cm
from dsl import model as m
from dsl.chains import Chain, Fixed, RotateZYX, Translate
from dsl.errors import Diagnostic
from dsl.fields import q_of
from dsl.free_outputs import covered
from dsl.node import Node
from dsl.scene_spec import Distribution
from dsl.signal_typing import constraint_dims, output_dims
from dsl.stored import store_text
from dsl.units import ANGLE, LENGTH, RATE, TIME, Dims, dims_words, format_quantity
from dsl.yaml.writer import field_dims
from snapfit.explain_elements import element_lines, free_lines, state_run_note
from snapfit.graph import state_graph
from snapfit.scene_text import scene_lines

if TYPE_CHECKING:  # the caps come from the preflight, which has imported the runtime
    from runtime.impact import SpeedCap


def _quantity(value_si: float, dims: Dims | None) -> str:
    return format_quantity(value_si, dims) if dims is not None else f"{value_si:g} (SI)"


def _table(rows: Sequence[Sequence[str]], indent: str = "  ") -> list[str]:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    return [(indent + "  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True))).rstrip()
            for r in rows]


# --- chains ------------------------------------------------------------------------------


def _transform_text(t: Translate | RotateZYX | Fixed) -> tuple[str, str]:
    """(what the transform does, which coordinates it brings and of which kind)."""
    if isinstance(t, Fixed):
        parts = []
        for field, value in (("xyz_m", t.xyz_m), ("rpy_rad", t.rpy_rad)):
            if any(value):
                dims = field_dims(Fixed, field)
                shown = ", ".join(_quantity(v, dims) for v in value)
                parts.append(f"{field.split('_')[0]} [{shown}]")
        return "fixed " + (", ".join(parts) or "identity"), "-"
    kind = "uncertain" if t.uncertain else "feature"
    if isinstance(t, Translate):
        axes = ", ".join(f"{a.axis}: {'-' if a.sign == -1 else ''}{a.coord}" for a in t.axes)
        return f"translate {axes}", f"{kind} {', '.join(a.coord for a in t.axes)}"
    return f"rotate_zyx {', '.join(t.coords)}", f"{kind} {', '.join(t.coords)}"


def _chain_lines(task: m.Task, name: str, chain: Chain) -> list[str]:
    lines = [f"chain {name}: {chain.o1} -> {chain.f1} -> {chain.f2} -> {chain.o2}"]
    for role in ("o1", "o2"):
        ref = getattr(chain, role)
        frame = task.frames.get(ref)
        where = f"{frame.source} frame '{frame.ref}'" if frame is not None else "not a frame"
        lines.append(f"  {role} = {ref}: {where}")
    for link, (a, b) in (("o1_f1", (chain.o1, chain.f1)), ("f1_f2", (chain.f1, chain.f2)),
                         ("f2_o2", (chain.f2, chain.o2))):
        lines.append(f"  {link}: {a} -> {b}")
        rows = [_transform_text(t) for t in getattr(chain, link)]
        lines += _table(rows, "    ") if rows else ["    (identity)"]
    lines.append(f"  feature coordinates: {', '.join(chain.feature_coords()) or 'none'}")
    unc = []
    for c in chain.uncertainty_coords():
        d = task.scene.uncertainties.get(c)
        unc.append(f"{c} ~ {_distribution(d)}" if d is not None else f"{c} (no distribution)")
    lines.append(f"  uncertainty coordinates: {', '.join(unc) or 'none'}")
    return lines


def _distribution(d: Distribution) -> str:
    values = ", ".join(format_quantity(p, d.dims) for p in d.params_si)
    return values if d.kind == "fixed" else f"{d.kind} [{values}]"


# --- states ------------------------------------------------------------------------------


def _default_gain(task: m.Task, mode: str, out: Dims | None) -> str:
    """The gain a constraint without its own takes from ``defaults``, marked as such."""
    d = task.defaults
    if mode in ("position", "hold", "spiral", "wiggle"):
        value, field = d.position_gain_per_s, "position_gain_per_s"
    elif mode in ("force", "compliant") and out in (LENGTH, ANGLE):
        value, field = ((d.force_gain_m_per_s_n, "force_gain_m_per_s_n") if out == LENGTH
                        else (d.torque_gain_rad_per_s_nm, "torque_gain_rad_per_s_nm"))
    else:
        return "-"
    return f"{format_quantity(value, field_dims(m.Defaults, field))} (default)"


def _named(text: str, c: Node, field: str) -> str:
    """A value, followed by the parameter expression it was written as: ``3 N (contact)``."""
    source = c.src(field)
    return f"{text} ({source})" if source is not None else text


def _constraint_row(task: m.Task, out: str, c: cm.Constraint, dims: Dims | None) -> list[str]:
    def sd(field: str) -> Dims | None:
        return constraint_dims(c.mode, field, dims) if dims is not None else None

    def shown(value_si: float, dims: Dims | None, field: str = "") -> str:
        return _named(_quantity(value_si, dims), c, field)

    gain = _default_gain(task, c.mode, dims)
    if isinstance(c, cm.PositionMode):
        setpoint = (shown(c.setpoint_si, sd("position"), "setpoint_si")
                    + (" (relative)" if c.relative else ""))
        if c.gain_per_s is not None:
            gain = shown(c.gain_per_s, RATE, "gain_per_s")
    elif isinstance(c, cm.HoldMode):
        setpoint = "entry value"
        if c.gain_per_s is not None:
            gain = shown(c.gain_per_s, RATE, "gain_per_s")
    elif isinstance(c, cm.VelocityMode):
        setpoint = shown(c.velocity_si, sd("velocity"), "velocity_si") + (
            f" (profile {c.profile})" if c.profile is not None else "")
    elif isinstance(c, cm.ForceMode):
        setpoint = shown(c.setpoint_si, sd("force"), "setpoint_si")
        if c.gain_si is not None:
            gain = shown(c.gain_si, sd("gain"), "gain_si")
    elif isinstance(c, cm.SpiralMode | cm.WiggleMode):
        setpoint = pattern_text(c, dims)
        if c.gain_per_s is not None:
            gain = shown(c.gain_per_s, RATE, "gain_per_s")
    else:
        setpoint = f"stiffness {shown(c.stiffness_si, sd('stiffness'), 'stiffness_si')}"
        if c.gain_si is not None:
            gain = shown(c.gain_si, sd("gain"), "gain_si")
    expr = getattr(c, "expr", None)
    if expr is not None:  # read every tick
        setpoint = f"{expr.to_text()} (every tick)" + (" (relative)" if getattr(
            c, "relative", False) else "")
    return [out, c.mode, setpoint, gain]


def pattern_text(c: cm.SpiralMode | cm.WiggleMode, dims: Dims | None) -> str:
    """``with y: pitch 1 mm, speed 10 mm/s, radius 5 mm`` / ``1 deg at 2 Hz``."""
    if isinstance(c, cm.SpiralMode):
        parts = [f"{q_of(cm.SpiralMode, f).key} "
                 f"{_named(_quantity(getattr(c, f), q_of(cm.SpiralMode, f).dims), c, f)}"
                 for f in ("pitch_m", "speed_m_s", "radius_m")]
        return f"with {c.partner}: {', '.join(parts)} (around the entry value)"
    return (f"{_named(_quantity(c.amplitude_si, dims), c, 'amplitude_si')} at "
            f"{_named(_quantity(c.frequency_hz, RATE), c, 'frequency_hz')} "
            "(around the entry value)")


def _state_lines(task: m.Task, name: str, state: m.State) -> list[str]:
    head = (f"state {name}" + (" (initial)" if name == task.initial else "")
            + state_run_note(state))
    lines = [head + (f": {state.description}" if state.description else "")]
    dims = output_dims(task)
    rows = [["output", "mode", "setpoint", "gain"]]
    rows += [_constraint_row(task, o, c, dims.get(o)) for o, c in state.constraints.items()]
    lines += _table(rows)
    said = set(state.free)
    if state.run is not None and state.run.element in task.elements:
        said |= set(task.elements[state.run.element].free)  # what the element leaves free
    # check warns of the unsaid ones, for a state running an element at the element
    lines += free_lines(task, covered(state), said, warned=state.run is None)
    for st in state.stores:  # stored values (docs/language.md, "Stored values")
        lines.append(f"  store {store_text(st)}")
    return lines


def _graph_lines(task: m.Task) -> list[str]:
    finals = ", ".join(f"{n} ({k})" for n, k in task.final.items())
    lines = [f"transitions (initial {task.initial}; final {finals})"]
    rows = []
    for e in state_graph(task).edges:
        how = {"transition": "when", "timeout": "timeout", "failure": "fail_if"}[e.kind]
        rows.append([e.source, "->", e.target, how, e.label.removeprefix("fail_if ")])
    lines += _table(rows)
    for name, state in task.states.items():
        if state.timeout is None:
            lines.append(f"  {name} has no timeout")
    return lines


def _snap_model_lines(task: m.Task) -> list[str]:
    """Each model file of ``snap(model="...")``: where it is, its window and threshold."""
    from learn.errors import ModelError
    from learn.provenance import LearnedOn
    from learn.snap_model import SnapModel
    from runtime.snap_models import model_path, model_refs

    refs = model_refs(task)
    if not refs:
        return []
    lines = ["snap models (snap(model=...), docs/learning.md)"]
    for written in dict.fromkeys(r.keyword.value for r in refs):
        path = model_path(task, written)
        try:
            sm = SnapModel.load(path)
        except ModelError as e:
            lines.append(f"  {written}: cannot be used: {e.reason}")
            continue
        lay = sm.layout
        snaps = sm.provenance.get("snaps", "?")
        learned = LearnedOn.of(sm.provenance)
        lines.append(f"  {written}: {' '.join(lay.channels)}, {lay.samples} samples "
                     f"{lay.spacing_s * 1e3:g} ms apart (snap at sample {lay.snap_index}), "
                     f"cov {sm.cov}, p {sm.p:g}, c^2 {sm.c * sm.c:.1f}; fitted on {snaps} "
                     "snaps " + (f"of {learned.words()}" if learned is not None
                                 else "(of a task it does not record: an older model)"))
    return [*lines, ""]


def explain_text(task: m.Task, warnings: Sequence[Diagnostic], source: str,
                 caps: Sequence[SpeedCap] = (), notes: Sequence[Diagnostic] = ()) -> str:
    """The operator's reading of ``task`` (loaded from ``source``), its warnings and its
    notes (``snapfit.model_notes``: listed only where there are any); ``caps``: the
    speeds the impact-speed cap lowers at home (``snapfit.preflight``)."""
    lines = [f"task {task.task} (version {task.version}), from {source}"]
    if task.description:
        lines.append(f"  {task.description}")
    lines.append(f"  robot {task.robot.model or task.robot.mjcf}, control period "
                 f"{format_quantity(task.robot.control_period_s, TIME)}; scene {task.scene.name}")
    lines.append("")
    lines += scene_lines(task)
    if task.params:
        lines.append("parameters")
        lines += _table([[name, p.text, "" if p.text == (v := format_quantity(
            p.value_si, p.dims)) else f"= {v}"] for name, p in task.params.items()])
        lines.append("")
    if task.scene.uncertainties:
        # Each seed samples these; the chains' uncertainty coordinates are among them, the
        # rest place the scene (a part's pose): `sweep --vary NAME=RANGE` overrides any.
        chain_of = {c: n for n, chain in task.chains.items() for c in chain.uncertainty_coords()}
        lines.append("uncertainties (sampled by each run's seed; sweep --vary overrides them)")
        lines += _table([[name, _distribution(d),
                          f"coordinate of chain {chain_of[name]}" if name in chain_of
                          else "places the scene (in no chain)"]
                         for name, d in task.scene.uncertainties.items()])
        lines.append("")
    for name, chain in task.chains.items():
        lines += [*_chain_lines(task, name, chain), ""]
    dims = output_dims(task)
    lines.append("outputs")
    lines += _table([[o, out.expr.to_text(), dims_words(dims[o]) if o in dims else "?"]
                     for o, out in task.outputs.items()])
    lines.append("")
    lines += element_lines(task, _table, lambda t, o, c: _constraint_row(t, o, c, dims.get(o)))
    for name, state in task.states.items():
        lines += [*_state_lines(task, name, state), ""]
    lines += [*_graph_lines(task), ""]
    lines += _snap_model_lines(task)
    from snapfit.explain_profiles import profile_lines  # as the snap models: lazily
    lines += profile_lines(task, caps)
    lines.append(f"warnings: {len(warnings) or 'none'}")
    lines += ["  " + line for w in warnings for line in w.render().splitlines()]
    if notes:
        lines.append(f"notes: {len(notes)}")
        lines += ["  " + line for n in notes for line in n.render().splitlines()]
    return "\n".join(lines) + "\n"


__all__ = ["explain_text"]
