"""A :class:`dsl.model.Task` -> YAML task text, in the style of the shipped task files.

Quantities are written with readable units (``format_quantity``), constraints in their
short forms (``hold``, ``{position: 5 mm}``), transitions as ``"COND -> STATE"`` and
timeouts as ``3 s -> failed``. ``dsl.load_text(write_yaml(t)) == t`` for every task a
YAML file can express (model equality ignores positions).

The sections are written through the YAML front end's own key tables (``SECTIONS``), so a
key added to a table is written without a change here; a field's unit comes from its
:class:`dsl.fields.Q` on the model. ``dsl.schema`` reads the same tables.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import yaml

from dsl import control_modes as cm
from dsl import model as m
from dsl.chains import Chain, Fixed, FrameSpec, RotateZYX, Translate
from dsl.elements import Element, ElementStep, own_parts
from dsl.errors import SnapfitError
from dsl.estimators import Estimator
from dsl.expression_tree import Name
from dsl.fields import q_of
from dsl.node import Node
from dsl.robot_spec import Limits, RobotSpec
from dsl.scene_spec import Distribution, SceneSpec, SensorSpec
from dsl.signal_typing import constraint_dims, output_dims
from dsl.stored import store_text
from dsl.trees import TaskTree, TreeNode
from dsl.units import DIMENSIONLESS, Dims, format_frequency, format_quantity
from dsl.yaml.chains import CHAIN_KEYS
from dsl.yaml.elements import ELEMENT_KEYS, TREE_KEYS, node_data
from dsl.yaml.estimators import ESTIMATOR_KEYS
from dsl.yaml.front import (
    _DEFAULTS,
    _LIMITS,
    _ROBOT,
    _SCENE,
    _SENSOR,
    _TASK,
)
from dsl.yaml.reader import Key
from dsl.yaml.states import _STATE

# Model classes read by a key table: the YAML key -> field mapping of each section.
SECTIONS: dict[type[Node], Mapping[str, Key]] = {
    m.Task: _TASK,
    RobotSpec: _ROBOT,
    Limits: _LIMITS,
    SceneSpec: _SCENE,
    SensorSpec: _SENSOR,
    Chain: CHAIN_KEYS,
    m.Defaults: _DEFAULTS,
    m.State: _STATE,
    Estimator: ESTIMATOR_KEYS,
    Element: ELEMENT_KEYS,
    TaskTree: TREE_KEYS,
}

class NotWritableError(SnapfitError):
    """The task holds a value that a YAML task file cannot express. ``field``: where."""

    def __init__(self, field: str, message: str) -> None:
        self.field = field
        super().__init__(f"{field}: {message}")


def field_dims(model: type[Node], field: str) -> Dims:
    """The dimension of a quantity field of ``model`` (its :class:`dsl.fields.Q`)."""
    dims = q_of(model, field).dims
    if dims is None:
        raise NotWritableError(field, "its dimension is the output's")
    return dims


# --- YAML styling: which nodes are flow, which strings quoted ------------------------------


class _Flow(dict[str, Any]):
    """A mapping written on one line: ``{position: 5 mm}``."""


class _FlowList(list[Any]):
    """A list written on one line: ``[phi, theta, psi]``."""


class _Quoted(str):
    """A string written in double quotes (conditions, which hold ``<`` and ``>``)."""

    __slots__ = ()


class _Dumper(yaml.SafeDumper):
    def increase_indent(self, flow: bool = False, indentless: bool = False) -> None:
        # Indent block lists under their key ("  - item"), as the shipped files do.
        super().increase_indent(flow, False)


def _represent_flow(d: yaml.SafeDumper, data: dict[str, Any]) -> yaml.Node:
    return d.represent_mapping("tag:yaml.org,2002:map", data.items(), flow_style=True)


def _represent_flow_list(d: yaml.SafeDumper, data: list[Any]) -> yaml.Node:
    return d.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=True)


def _represent_quoted(d: yaml.SafeDumper, data: str) -> yaml.Node:
    return d.represent_scalar("tag:yaml.org,2002:str", str(data), style='"')


def _represent_dict(d: yaml.SafeDumper, data: dict[str, Any]) -> yaml.Node:
    return d.represent_mapping("tag:yaml.org,2002:map", data.items(), flow_style=False)


_Dumper.add_representer(_Flow, _represent_flow)
_Dumper.add_representer(_FlowList, _represent_flow_list)
_Dumper.add_representer(_Quoted, _represent_quoted)
_Dumper.add_representer(dict, _represent_dict)


# --- values -------------------------------------------------------------------------------


def _quantity(value_si: float, dims: Dims, source: str | None = None) -> Any:
    """A quantity in readable units, or the parameter expression it was written as."""
    if source is not None:
        return source
    text = format_quantity(value_si, dims)
    # A plain number reads better unquoted; the reader takes either.
    return float(text) if dims == DIMENSIONLESS else text


def _distribution(d: Distribution) -> Any:
    if d.kind == "fixed":
        return _quantity(d.params_si[0], d.dims, d.src("params_si[0]"))
    return _Flow({d.kind: _FlowList(_quantity(p, d.dims, d.src(f"params_si[{i}]"))
                                    for i, p in enumerate(d.params_si))})


def _transform(t: Translate | RotateZYX | Fixed) -> dict[str, Any]:
    if isinstance(t, Translate):
        axes = _Flow({a.axis: ("-" if a.sign == -1 else "") + a.coord for a in t.axes})
        out: dict[str, Any] = {"translate": axes}
    elif isinstance(t, RotateZYX):
        out = {"rotate_zyx": _FlowList(t.coords)}
    else:
        parts = _Flow()
        for field in ("xyz_m", "rpy_rad"):
            value = getattr(t, field)
            if any(value):
                parts[q_of(Fixed, field).key] = _FlowList(
                    _quantity(v, field_dims(Fixed, field), t.src(f"{field}[{i}]"))
                    for i, v in enumerate(value))
        return {"fixed": parts}
    if t.uncertain:
        out["uncertain"] = True
    return out


def _outputs(outputs: Mapping[str, m.Output]) -> Any:
    items = [name if isinstance(o.expr, Name) and o.expr.id == name
             else _Flow({name: o.expr.to_text()}) for name, o in outputs.items()]
    return _FlowList(items) if all(isinstance(i, str) for i in items) else items


# The fields of a constraint that an expression read every tick (``c.expr``) stands for.
_SETPOINT_FIELDS = ("setpoint_si", "velocity_si")


def _constraint(c: Any, out_dims: Dims | None, output: str) -> Any:
    def q(value_si: float, field: str, model_field: str) -> Any:
        want = constraint_dims(c.mode, field, out_dims) if out_dims is not None else None
        if want is None:
            raise NotWritableError(f"constraints.{output}", f"{c.mode} control on an output "
                                   "that is neither a length nor an angle")
        # A setpoint read every tick is written as its expression; only the setpoint: a
        # force's gain beside it was written as the setpoint's expression too.
        if model_field in _SETPOINT_FIELDS and getattr(c, "expr", None) is not None:
            return c.expr.to_text()
        return _quantity(value_si, want, c.src(model_field))

    if isinstance(c, cm.SpiralMode | cm.WiggleMode):
        return _pattern(c, out_dims)
    if isinstance(c, cm.HoldMode):
        if c.gain_per_s is None:
            return "hold"
        return _Flow({"hold": True, "gain": _quantity(c.gain_per_s,
                                                      field_dims(cm.HoldMode, "gain_per_s"),
                                                      c.src("gain_per_s"))})
    out = _Flow()
    if isinstance(c, cm.PositionMode):
        out["position"] = q(c.setpoint_si, "position", "setpoint_si")
        if c.relative:
            out["relative"] = True
        if c.gain_per_s is not None:
            out["gain"] = _quantity(c.gain_per_s, field_dims(cm.PositionMode, "gain_per_s"),
                                    c.src("gain_per_s"))
        return out
    if isinstance(c, cm.VelocityMode):
        out["velocity"] = q(c.velocity_si, "velocity", "velocity_si")
        if c.profile is not None:
            out["profile"] = c.profile
        return out
    if isinstance(c, cm.ForceMode):
        out["force"] = q(c.setpoint_si, "force", "setpoint_si")
    else:
        inner = _Flow({"stiffness": q(c.stiffness_si, "stiffness", "stiffness_si")})
        if c.gain_si is not None:
            inner["gain"] = q(c.gain_si, "gain", "gain_si")
        return _Flow({"compliant": inner})
    if c.gain_si is not None:
        out["gain"] = q(c.gain_si, "gain", "gain_si")
    return out


def _pattern(c: cm.SpiralMode | cm.WiggleMode, out_dims: Dims | None) -> Any:
    """``{spiral: y, pitch: 1 mm, ...}`` / ``{wiggle: 1 deg, frequency: 2 Hz}``."""
    model = type(c)
    if isinstance(c, cm.SpiralMode):
        out = _Flow({"spiral": c.partner})
        fields: tuple[str, ...] = ("pitch_m", "speed_m_s", "radius_m")
    else:
        out = _Flow({"wiggle": _quantity(c.amplitude_si, out_dims or (0, 0, 0, 0),
                                         c.src("amplitude_si"))})
        fields = ("frequency_hz",)
    for field in fields:
        value = getattr(c, field)
        out[q_of(model, field).key] = (
            c.src(field) or format_frequency(value) if field == "frequency_hz"
            else _quantity(value, field_dims(model, field), c.src(field)))
    if c.gain_per_s is not None:
        out["gain"] = _quantity(c.gain_per_s, field_dims(model, "gain_per_s"),
                                c.src("gain_per_s"))
    return out


class _Writer:
    """Turns model nodes into plain YAML data, section by section, through the key tables."""

    def __init__(self, task: m.Task) -> None:
        self.task = task
        self.out_dims = output_dims(task)

    def section(self, node: Node, table: Mapping[str, Key]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for key, spec in table.items():
            value = getattr(node, spec.field)
            if (value is None and isinstance(node, RobotSpec) and spec.field == "model"
                    and node.mjcf is None):
                raise NotWritableError("robot.model", "a YAML file cannot say 'no model'; "
                                       "an absent key means the default model")
            if value is None or (not spec.required and value in ("", (), {})):
                continue  # absent optional keys stay absent
            written = self.value(node, spec.field, value)
            if not spec.required and isinstance(written, list | dict) and not written:
                continue  # all of it was the element's (a state that runs one)
            out[key] = written
        return out

    def value(self, owner: Node, field: str, value: Any) -> Any:
        if isinstance(value, Node) and type(value) in SECTIONS:
            return self.section(value, SECTIONS[type(value)])
        if isinstance(owner, m.State | Element):
            return self.state_value(owner, field, value)
        if isinstance(value, TreeNode):
            return node_data(value)
        if isinstance(owner, Chain) and isinstance(value, tuple):
            return [_transform(t) for t in value]
        if field == "outputs":
            return _outputs(value)
        if isinstance(value, dict):
            return {k: self.item(v) for k, v in value.items()}
        if isinstance(value, float):
            return _quantity(value, field_dims(type(owner), field), owner.src(field))
        if isinstance(value, tuple) and all(isinstance(v, float) for v in value):
            return _FlowList(_quantity(v, field_dims(type(owner), field),
                                       owner.src(f"{field}[{i}]"))
                             for i, v in enumerate(value))
        if isinstance(value, tuple):
            return _FlowList(value)
        return value

    def item(self, v: Any) -> Any:
        if isinstance(v, m.Param):
            return v.text
        if isinstance(v, Distribution):
            return _distribution(v)
        if isinstance(v, FrameSpec):
            return _Flow({v.source: v.ref})
        if isinstance(v, Node) and type(v) in SECTIONS:
            return self.section(v, SECTIONS[type(v)])
        return v

    def state_value(self, state: m.State | Element, field: str, value: Any) -> Any:
        if isinstance(state, m.State) and state.run is not None:
            own_constraints, own_transitions = own_parts(self.task, state)
            value = {"constraints": own_constraints,
                     "transitions": own_transitions}.get(field, value)
        if field == "run":
            return f"{value.element} -> {value.target}"
        if isinstance(value, ElementStep):
            dims = self.out_dims.get(value.output, DIMENSIONLESS)
            return _Flow({value.output: _quantity(value.distance_si, dims,
                                                  value.src("distance_si"))})
        if field == "stops":
            return [_Quoted(c.to_text()) for c in value]
        if field == "free":
            return _FlowList(value)
        if field == "constraints":
            return {o: _constraint(c, self.out_dims.get(o), o) for o, c in value.items()}
        if field == "transitions":
            return [_Quoted(f"{t.condition.to_text()} -> {t.target}") for t in value]
        if field == "timeout":
            after = value.src("after_s") or format_quantity(
                value.after_s, field_dims(m.Timeout, "after_s"))
            return f"{after} -> {value.target}"
        if field == "fail_if":
            return [_Quoted(c.to_text()) for c in value]
        if field == "stores":
            return [_Quoted(store_text(st)) for st in value]
        return value


def write_yaml(task: m.Task) -> str:
    """The task as YAML task-file text; ``dsl.load_text`` reads it back to an equal task.

    Raises NotWritableError for a value no YAML file can express (a task built in code
    with ``robot.model = None``).
    """
    data = _Writer(task).section(task, _TASK)
    text: str = yaml.dump(data, Dumper=_Dumper, sort_keys=False, allow_unicode=True,
                          width=10_000, default_flow_style=False)
    # A blank line around each top-level block and between states, as a person writes them.
    lines: list[str] = []
    in_states = False
    for line in text.splitlines():
        top = not line.startswith(" ")
        if top and lines and (lines[-1].startswith(" ") or line.endswith(":")):
            lines.append("")
        elif in_states and _is_state_head(line) and lines[-1] != "states:":
            lines.append("")
        if top:
            in_states = line == "states:"
        lines.append(line)
    return "\n".join(lines) + "\n"


def _is_state_head(line: str) -> bool:
    return line.startswith("  ") and not line.startswith("   ")


__all__ = ["SECTIONS", "NotWritableError", "field_dims", "write_yaml"]
