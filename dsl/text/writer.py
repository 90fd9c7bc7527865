"""A Task -> canonical ``.task`` text, such that ``load_text(write_task(t), syntax="task") == t``.

The text is built as :class:`Line` objects, each with the key paths of the statements it
holds (its anchors): :mod:`dsl.text.format` uses them to put a file's comments back next
to their statements. Quantities are shown in readable units (``dsl.units.format_quantity``)
unless a ``spell`` function gives the text an author wrote for that key path.

Canonical layout: sections in the order task, params, robot, scene, frames, chains, outputs,
defaults, start, final, states; one statement per line, blocks indented by 4 spaces, one
blank line before each block; in a state, constraints in output order (all plain ``hold``
outputs with one gain on one line, after the others), then ``until``, ``fail_if``, ``on_failure``,
``timeout``.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from dataclasses import dataclass

from dsl import control_modes as cm
from dsl import model as m
from dsl.chains import Fixed, RotateZYX, Transform
from dsl.elements import Element, own_parts
from dsl.expression_tree import Name
from dsl.fields import default, keyed, q_of, required
from dsl.node import Node
from dsl.presets import preset_values
from dsl.robot_spec import RobotSpec
from dsl.signal_typing import constraint_dims, output_dims
from dsl.stored import store_text
from dsl.text.estimators import estimator_lines
from dsl.text.trees import tree_lines
from dsl.units import (
    DIMENSIONLESS,
    Dims,
    UnitError,
    format_frequency,
    format_quantity,
    parse_quantity,
)

INDENT = "    "

Spell = Callable[[str], str | None]

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


@dataclass(frozen=True)
class Line:
    """One line of output: its text, depth, anchors, and whether a blank line precedes it."""

    text: str
    depth: int = 0
    anchors: tuple[str, ...] = ()
    blank_before: bool = False


def text(value: str) -> str:
    """A name as it is, anything else as a JSON string (which the grammar reads back)."""
    if _NAME.match(value):
        return value
    return quoted(value)


def quoted(value: str) -> str:
    """A JSON string, always (a description is a STRING even when it is one word)."""
    quoted = json.dumps(value, ensure_ascii=False)
    # Characters that some readers take for line ends stay escaped.
    for ch in ("\x85", "\u2028", "\u2029"):
        quoted = quoted.replace(ch, f"\\u{ord(ch):04x}")
    return quoted


class _Writer:
    def __init__(self, task: m.Task, spell: Spell | None) -> None:
        self.task = task
        self.spell = spell
        self.lines: list[Line] = []
        self.dims = output_dims(task)

    def add(self, line: str, depth: int = 0, anchors: tuple[str, ...] = (),
            blank: bool = False) -> None:
        self.lines.append(Line(line, depth, anchors, blank))

    def q(self, path: str, value_si: float, dims: Dims, source: str | None = None) -> str:
        """A quantity: its parameter expression (``source``) if it has one; as the author
        spelt it if that still says this value; else readable."""
        if source is not None:
            return source
        written = self.spell(path) if self.spell is not None else None
        if written is not None:
            try:
                back = parse_quantity(written)
            except UnitError:  # pragma: no cover - the front end read this very text
                back = None
            # The value decides, not the unit: a wrong unit stays for dsl.checks to report.
            if back is not None and back.value_si == value_si:
                return written
        return format_quantity(value_si, dims)

    def keyed(self, node: Node, section: str) -> list[str]:
        """``word quantity`` of each quantity field of ``node`` that is required or not at
        its default, in field order (the keys and units come from ``dsl.fields``)."""
        model = type(node)
        parts = []
        preset = preset_values(model.__name__, dict(node))  # a preset's values go unsaid
        for key, (field, q) in keyed(model).items():
            value = getattr(node, field)
            if field in preset:
                if value == preset[field]:
                    continue  # said by the preset; a value other than the preset's is said
            elif value is None or (not required(model, field)
                                   and value == default(model, field)):
                continue
            assert q.dims is not None
            parts.append(f"{key} {self.q(f'{section}.{key}', value, q.dims, node.src(field))}")
        return parts

    # --- sections -----------------------------------------------------------------------

    def header(self) -> None:
        t = self.task
        words = ["task", text(t.task), f"v{t.version}"]
        if t.description:
            words.append(text(t.description))
        self.add(" ".join(words), anchors=("task",))

    def robot(self) -> None:
        r = self.task.robot
        self.add(f"robot {text(r.model)}:" if r.model else "robot:", anchors=("robot",),
                 blank=True)
        if r.mjcf is not None:
            self.add(f"mjcf {text(r.mjcf)}", 1, ("robot.mjcf",))
        if r.interface is not None:
            self.add(f"interface {text(r.interface)}", 1, ("robot.interface",))
        if r.joints:
            self.add("joints " + " ".join(r.joints), 1, ("robot.joints",))
        self.add(f"flange {text(r.flange)}", 1, ("robot.flange",))
        if r.ft_sensor is not None:
            self.add(f"ft_sensor {text(r.ft_sensor)}", 1, ("robot.ft_sensor",))
        for part in self.keyed(r, "robot"):
            self.add(part, 1, (f"robot.{part.split()[0]}",))
        if r.home_q_rad is not None:
            angle = q_of(RobotSpec, "home_q_rad").dims
            assert angle is not None
            home = ", ".join(self.q(f"robot.home[{i}]", v, angle, r.src(f"home_q_rad[{i}]"))
                             for i, v in enumerate(r.home_q_rad))
            self.add(f"home {home}", 1, ("robot.home",))
        self.add("limits " + ", ".join(self.keyed(r.limits, "robot.limits")), 1,
                 ("robot.limits",))

    def scene(self) -> None:
        s = self.task.scene
        params = "".join(f" {k}={_param(v)}" for k, v in s.params.items())
        self.add(f"scene {text(s.name)}{params}:", anchors=("scene",), blank=True)
        for name, dist in s.uncertainties.items():
            path = f"scene.uncertainties.{name}"
            values = ", ".join(self.q(f"{path}[{i}]", v, dist.dims, dist.src(f"params_si[{i}]"))
                               for i, v in enumerate(dist.params_si))
            self.add(f"uncertain {name} {dist.kind}({values})", 1, (path,))
        preset = [] if s.sensor.preset is None else [f"preset {text(s.sensor.preset)}"]
        self.add("sensor " + ", ".join(preset + self.keyed(s.sensor, "scene.sensor")), 1,
                 ("scene.sensor",))

    def frames(self) -> None:
        for i, (name, frame) in enumerate(self.task.frames.items()):
            self.add(f"frame {name} = {frame.source} {text(frame.ref)}",
                     anchors=(f"frames.{name}",), blank=i == 0)

    def transform(self, t: Transform, path: str) -> str:
        if isinstance(t, Fixed):
            parts = ["fixed"]
            for field in ("xyz_m", "rpy_rad"):
                values, q = getattr(t, field), q_of(Fixed, field)
                name, dims = q.key, q.dims
                assert dims is not None
                if any(values):
                    shown = ", ".join(self.q(f"{path}.{name}[{i}]", v, dims,
                                             t.src(f"{field}[{i}]"))
                                      for i, v in enumerate(values))
                    parts.append(f"{name}({shown})")
            return " ".join(parts)
        prefix = "uncertain " if t.uncertain else ""
        if isinstance(t, RotateZYX):
            return f"{prefix}rotate_zyx {' '.join(t.coords)}"
        axes = [a.axis if (a.coord == a.axis and a.sign == 1)
                else f"{a.axis}={'-' if a.sign < 0 else ''}{a.coord}" for a in t.axes]
        return f"{prefix}translate {' '.join(axes)}"

    def chains(self) -> None:
        for name, ch in self.task.chains.items():
            base = f"chains.{name}"
            self.add(f"chain {name}: {ch.o1} -> {ch.f1} -> {ch.f2} -> {ch.o2}",
                     anchors=(base,), blank=True)
            for link in ("o1_f1", "f1_f2", "f2_o2"):
                parts = [self.transform(t, f"{base}.{link}[{i}]")
                         for i, t in enumerate(getattr(ch, link))]
                body = f" {'; '.join(parts)}" if parts else ""
                self.add(f"{link}:{body}", 1, (f"{base}.{link}",))

    def outputs(self) -> None:
        plain: list[str] = []
        first = True

        def flush() -> None:
            nonlocal first
            if plain:
                self.add("outputs " + " ".join(plain), anchors=tuple(f"outputs.{n}" for n in plain),
                         blank=first)
                plain.clear()
                first = False

        for name, out in self.task.outputs.items():
            if isinstance(out.expr, Name) and out.expr.id == name:
                plain.append(name)
                continue
            flush()
            self.add(f"output {name} = {out.expr.to_text()}", anchors=(f"outputs.{name}",),
                     blank=first)
            first = False
        flush()

    def defaults(self) -> None:
        self.add("defaults " + ", ".join(self.keyed(self.task.defaults, "defaults")),
                 anchors=("defaults",), blank=True)

    def ends(self) -> None:
        self.add(f"start {self.task.initial}", anchors=("initial",), blank=True)
        finals = ", ".join(f"{name} {kind}" for name, kind in self.task.final.items())
        self.add(f"final {finals}", anchors=("final",))

    # --- states -------------------------------------------------------------------------

    def constraint(self, out: str, c: cm.Constraint, path: str) -> str:
        out_dims = self.dims.get(out, DIMENSIONLESS)

        def dims(field: str) -> Dims:
            return constraint_dims(c.mode, field, out_dims) or DIMENSIONLESS

        def varying(field: str, value: float, d: Dims, src: str) -> str:
            expr = getattr(c, "expr", None)
            return expr.to_text() if expr is not None else self.q(f"{path}.{field}", value,
                                                                   d, c.src(src))

        if isinstance(c, cm.PositionMode):
            how = "by" if c.relative else "to"
            setpoint = varying("position", c.setpoint_si, out_dims, "setpoint_si")
            return f"move {out} {how} {setpoint}" + self.gain(path, c, "gain_per_s",
                                                               dims("gain"))
        if isinstance(c, cm.VelocityMode):
            speed = varying("velocity", c.velocity_si, dims("velocity"), "velocity_si")
            profile = f" profile {quoted(c.profile)}" if c.profile is not None else ""
            return f"move {out} at {speed}{profile}"
        if isinstance(c, cm.ForceMode):
            force = varying("force", c.setpoint_si, dims("force"), "setpoint_si")
            return f"force {out} {force}" + self.gain(path, c, "gain_si", dims("gain"))
        if isinstance(c, cm.SpiralMode | cm.WiggleMode):
            return self.pattern(out, c, path)
        assert isinstance(c, cm.CompliantMode)
        stiffness = self.q(f"{path}.compliant.stiffness", c.stiffness_si, dims("stiffness"),
                           c.src("stiffness_si"))
        return f"compliant {out} stiffness {stiffness}" + self.gain(path, c, "gain_si",
                                                                     dims("gain"))

    def pattern(self, out: str, c: cm.SpiralMode | cm.WiggleMode, path: str) -> str:
        """``spiral x y pitch ... speed ... radius ...`` or ``wiggle psi amplitude ...``."""
        def word(field: str) -> str:
            q = q_of(type(c), field)
            assert q.dims is not None
            text = self.q(f'{path}.{q.key}', getattr(c, field), q.dims, c.src(field))
            if field == "frequency_hz" and c.src(field) is None and text.endswith(" /s"):
                text = format_frequency(getattr(c, field))
            return f"{q.key} {text}"

        rate = q_of(cm.SpiralMode, "gain_per_s").dims
        assert rate is not None
        gain = self.gain(path, c, "gain_per_s", rate)
        if isinstance(c, cm.SpiralMode):
            fields = " ".join(word(f) for f in ("pitch_m", "speed_m_s", "radius_m"))
            return f"spiral {out} {c.partner} {fields}{gain}"
        amplitude = self.q(f"{path}.wiggle", c.amplitude_si, self.dims.get(out, DIMENSIONLESS),
                           c.src("amplitude_si"))
        return f"wiggle {out} amplitude {amplitude} {word('frequency_hz')}{gain}"

    def gain(self, path: str, c: Node, field: str, dims: Dims) -> str:
        value = getattr(c, field)
        if value is None:
            return ""
        return f" gain {self.q(f'{path}.gain', value, dims, c.src(field))}"

    def constraints(self, base: str, constraints: dict[str, cm.Constraint]) -> None:
        """A block's constraints: acting ones in output order, then the holds."""
        holds: dict[tuple[float | None, str | None], list[str]] = {}
        hold_of: dict[str, cm.HoldMode] = {}
        for out, c in constraints.items():
            if isinstance(c, cm.HoldMode):
                holds.setdefault((c.gain_per_s, c.src("gain_per_s")), []).append(out)
                hold_of[out] = c
            else:
                self.add(self.constraint(out, c, f"{base}.constraints.{out}"), 1,
                         (f"{base}.constraints.{out}",))
        # What does not move is held: one line per gain, after the constraints that act.
        for group in holds.values():
            rate = q_of(cm.HoldMode, "gain_per_s").dims
            assert rate is not None
            line = "hold " + " ".join(group) + self.gain(f"{base}.constraints.{group[0]}",
                                                          hold_of[group[0]], "gain_per_s", rate)
            self.add(line, 1, tuple(f"{base}.constraints.{o}" for o in group))

    def element(self, name: str, el: Element) -> None:
        base = f"elements.{name}"
        desc = f" {quoted(el.description)}" if el.description else ""
        self.add(f"element {name}{desc}:", anchors=(base,), blank=True)
        self.constraints(base, el.constraints)
        if el.free:
            self.add("free " + " ".join(el.free), 1, (f"{base}.free",))
        step = self.q(f"{base}.step", el.step.distance_si,
                      self.dims.get(el.step.output, DIMENSIONLESS), el.step.src("distance_si"))
        self.add(f"step {el.step.output} {step}", 1, (f"{base}.step",))
        for i, cond in enumerate(el.stops):
            self.add(f"stop {cond.to_text()}", 1, (f"{base}.stop[{i}]",))

    def state(self, name: str, s: m.State) -> None:
        base = f"states.{name}"
        desc = f" {quoted(s.description)}" if s.description else ""
        self.add(f"state {name}{desc}:", anchors=(base,), blank=True)
        constraints, transitions = own_parts(self.task, s)
        if s.run is not None:
            self.add(f"run {s.run.element} -> {s.run.target}", 1, (f"{base}.run",))
        self.constraints(base, constraints)
        if s.free:
            self.add("free " + " ".join(s.free), 1, (f"{base}.free",))
        for i, tr in enumerate(transitions):
            self.add(f"until {tr.condition.to_text()} -> {tr.target}", 1, (f"{base}.until[{i}]",))
        for i, cond in enumerate(s.fail_if):
            self.add(f"fail_if {cond.to_text()}", 1, (f"{base}.fail_if[{i}]",))
        if s.on_failure is not None:
            self.add(f"on_failure {s.on_failure}", 1, (f"{base}.on_failure",))
        for i, st in enumerate(s.stores):
            self.add(f"store {store_text(st)}", 1, (f"{base}.store[{i}]",))
        if s.timeout is not None:
            time = q_of(m.Timeout, "after_s").dims
            assert time is not None
            after = self.q(f"{base}.timeout", s.timeout.after_s, time,
                           s.timeout.src("after_s"))
            self.add(f"timeout {after} -> {s.timeout.target}", 1, (f"{base}.timeout",))

    def params(self) -> None:
        for i, (name, p) in enumerate(self.task.params.items()):
            self.add(f"param {name} = {p.text}", anchors=(f"params.{name}",), blank=i == 0)

    def write(self) -> list[Line]:
        self.header()
        self.params()
        self.robot()
        self.scene()
        self.frames()
        self.chains()
        self.outputs()
        self.defaults()
        self.ends()
        for name, el in self.task.elements.items():
            self.element(name, el)
        for name, s in self.task.states.items():
            self.state(name, s)
        estimator_lines(self.task.estimators, self.q, self.add)
        tree_lines(self.task.tree, self.add, text)
        return self.lines


def _param(value: int | float | str) -> str:
    if isinstance(value, str):
        return text(value)
    return repr(value) if isinstance(value, float) else str(value)


def task_lines(task: m.Task, spell: Spell | None = None) -> list[Line]:
    """The canonical lines of ``task``; ``spell(key_path)`` may give a quantity's text."""
    return _Writer(task, spell).write()


def render(lines: list[Line]) -> str:
    """Lines -> text: 4 spaces per depth, the blank lines, one final newline."""
    out: list[str] = []
    for line in lines:
        if line.blank_before and out:
            out.append("")
        out.append(INDENT * line.depth + line.text)
    return "\n".join(out) + "\n"


def write_task(task: m.Task) -> str:
    """The canonical ``.task`` text of ``task`` (no comments; see dsl.text.format)."""
    return render(task_lines(task))


__all__ = ["Line", "render", "task_lines", "write_task"]
