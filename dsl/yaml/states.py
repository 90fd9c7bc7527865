"""The ``states`` section of YAML task files: constraints, transitions, timeouts, guards.

Positions given to model nodes: a :class:`~dsl.model.Transition` and a
:class:`~dsl.model.Timeout` sit at their target state's name, so that an unknown state is
pointed at directly.
"""

from __future__ import annotations

from typing import Any

from yaml.nodes import MappingNode, Node, ScalarNode

from dsl import control_modes as cm
from dsl import model as m
from dsl.errors import TaskFileError
from dsl.expression_parser import parse_timeout, parse_transition
from dsl.expression_tree import Expr, Num
from dsl.fields import Sourced, q_of
from dsl.name_suggestions import did_you_mean
from dsl.node import Node as ModelNode
from dsl.stored import read_store
from dsl.units import Quantity, UnitError
from dsl.yaml.reader import Key, Reader, Skip, field_problem, is_null, join, kind_of
from dsl.yaml.values import expr_value, mapping_of, names_value, quantity_value, text_value

# YAML scalars that are no text: never a setpoint expression.
_PLAIN_TAGS = ("tag:yaml.org,2002:null", "tag:yaml.org,2002:bool")
_MODES = ["position", "hold", "velocity", "force", "compliant", "spiral", "wiggle"]
_MODE_KEYS = {
    "position": ["position", "gain", "relative"],
    "hold": ["hold", "gain"],
    "velocity": ["velocity", "profile"],
    "force": ["force", "gain"],
    "compliant": ["compliant"],
    "spiral": ["spiral", "pitch", "speed", "radius", "gain"],
    "wiggle": ["wiggle", "frequency", "gain"],
}


def _keep(model: type[ModelNode], field: str) -> Any:
    """A reader of a quantity whose dimension depends on the output: kept for dsl.checks."""
    def read(r: Reader, node: Node, path: str) -> float:
        q = r.field_value(node, path, q_of(model, field))
        r.quantities[path] = (q, r.pos(node))
        return q.value_si
    return read


def _varying(model: type[ModelNode], field: str) -> Any:
    """A setpoint: a quantity (as :func:`_keep`: ``(value, None)``) or an expression that
    reads signals, evaluated every tick (``(0.0, expr)``; typed by dsl.checks)."""
    def read(r: Reader, node: Node, path: str) -> tuple[float, Expr | None]:
        if isinstance(node, ScalarNode) and node.tag not in _PLAIN_TAGS:
            try:
                found = r.table.setpoint(str(node.value), r.pos(node), path)
            except UnitError:
                found = None  # reported as a quantity below
            except TaskFileError as e:
                raise r.absorb(e, path) from e
            if found is not None and not isinstance(found, Quantity):
                return 0.0, found
            if isinstance(found, Quantity) and isinstance(found.value_si, Sourced):
                # A constant expression (``3 mm + 0.5 mm``): as _keep, from the folded value.
                why = field_problem(q_of(model, field), found, str(node.value))
                if why is not None:
                    raise r.fail(node, why, path)
                r.quantities[path] = (found, r.pos(node))
                return found.value_si, None
        return _keep(model, field)(r, node, path), None
    return read


def _pattern(r: Reader, mode: str, pairs: dict[str, tuple[Node, str]], fields: dict[str, Any],
             node: Node, path: str) -> Any:
    """``{spiral: y, pitch: 1 mm, speed: 10 mm/s, radius: 5 mm}`` or ``{wiggle: 1 deg,
    frequency: 2 Hz}``: the search patterns."""
    model = cm.SpiralMode if mode == "spiral" else cm.WiggleMode
    v, sub = pairs[mode]
    if mode == "spiral":
        fields["partner"] = r.text(v, sub, "the spiral's second output")
        names = {"pitch": "pitch_m", "speed": "speed_m_s", "radius": "radius_m"}
    else:
        fields["amplitude_si"] = _keep(cm.WiggleMode, "amplitude_si")(r, v, sub)
        names = {"frequency": "frequency_hz"}
    for key, field in names.items():
        if key not in pairs:
            raise r.fail(node, f"missing key '{key}' in the {mode} of '{path.rsplit('.', 1)[-1]}'",
                         join(path, key))
        fnode, fsub = pairs[key]
        fields[field] = r.field_value(fnode, fsub, q_of(model, field)).value_si
    return r.build(model, fields, node, path)


def _compliant(r: Reader, node: Node, path: str) -> dict[str, Any]:
    keys = {"stiffness": Key("stiffness_si", _keep(cm.CompliantMode, "stiffness_si")),
            "gain": Key("gain_si", _keep(cm.CompliantMode, "gain_si"), False)}
    fields: dict[str, Any] = {}
    present = set()
    for key, vnode, sub in r.items(node, path, "compliant"):
        if key not in keys:
            r.unknown_key(vnode, key, sub, list(keys), "compliant")
            raise Skip(path)
        present.add(key)
        fields[keys[key].field] = keys[key].read(r, vnode, sub)
    if "stiffness" not in present:
        raise r.fail(node, "missing key 'stiffness' in compliant", join(path, "stiffness"))
    return fields


def _constraint(r: Reader, node: Node, path: str, output: str) -> Any:
    hint = "e.g. 'z: {position: 25 mm}', 'z: hold' or 'z: {velocity: -8 mm/s}'"
    if isinstance(node, ScalarNode) and node.value == "hold":
        return r.build(cm.HoldMode, {}, node, path)
    if isinstance(node, ScalarNode) and node.value == "free":
        block = "element" if path.startswith("elements.") else "state"
        raise r.fail(node, "'free' is not a constraint: an output left free has none; name "
                     f"it in the {block}'s 'free' list instead", path,
                     f"e.g. 'free: [{output}]' beside 'constraints:'")
    if not isinstance(node, MappingNode):
        near = did_you_mean(str(node.value), ["hold"]) if isinstance(node, ScalarNode) else ""
        raise r.fail(node, f"a constraint is 'hold' or a mapping with a mode "
                     f"({', '.join(_MODES)}); got {kind_of(node)}{near}", path, hint)
    pairs = {k: (v, sub) for k, v, sub in r.items(node, path, f"the constraint on '{output}'")}
    modes = [k for k in pairs if k in _MODES]
    if len(modes) > 1:
        raise r.fail(node, f"two modes for '{output}': {' and '.join(modes)}; give exactly one",
                     path)
    valid = _MODE_KEYS[modes[0]] if modes else [*_MODES, "gain", "relative"]
    bad = [k for k in pairs if k not in valid]
    for k in bad:
        r.unknown_key(pairs[k][0], k, pairs[k][1], valid, f"the constraint on '{output}'")
    if bad:
        raise Skip(path)
    if not modes:
        raise r.fail(node, f"missing mode: give one of {', '.join(_MODES)}", path, hint)
    mode = modes[0]
    v, sub = pairs[mode]
    fields: dict[str, Any] = {}
    if "gain" in pairs:
        gnode, gsub = pairs["gain"]
        if mode in ("position", "hold", "spiral", "wiggle"):
            gain = q_of(cm.PositionMode, "gain_per_s")
            fields["gain_per_s"] = r.field_value(gnode, gsub, gain).value_si
        else:
            fields["gain_si"] = _keep(cm.ForceMode, "gain_si")(r, gnode, gsub)
    if mode in ("spiral", "wiggle"):
        return _pattern(r, mode, pairs, fields, node, path)
    if mode == "position":
        fields["setpoint_si"], fields["expr"] = _varying(cm.PositionMode, "setpoint_si")(r, v, sub)
        if "relative" in pairs:
            fields["relative"] = r.boolean(*pairs["relative"], "relative")
        return r.build(cm.PositionMode, fields, node, path)
    if mode == "hold":
        if not (isinstance(v, ScalarNode) and v.tag == "tag:yaml.org,2002:bool" and
                v.value.lower() == "true"):
            raise r.fail(v, "write 'hold' alone, or 'hold: true' with a gain", sub)
        return r.build(cm.HoldMode, fields, node, path)
    if mode == "velocity":
        velocity, expr = _varying(cm.VelocityMode, "velocity_si")(r, v, sub)
        fields = {"velocity_si": velocity, "expr": expr}
        if "profile" in pairs:  # a learned approach model file (runtime/profiles.py)
            pnode, psub = pairs["profile"]
            fields.update(profile=text_value(r, pnode, psub), profile_pos=r.pos(pnode))
        return r.build(cm.VelocityMode, fields, node, path)
    if mode == "force":
        fields["setpoint_si"], fields["expr"] = _varying(cm.ForceMode, "setpoint_si")(r, v, sub)
        return r.build(cm.ForceMode, fields, node, path)
    return r.build(cm.CompliantMode, {**fields, **_compliant(r, v, sub)}, node, path)


def _constraints(r: Reader, node: Node, path: str) -> dict[str, Any]:
    read = mapping_of(_constraint, "constraints")
    return read(r, node, path)


def _transition(r: Reader, node: Node, path: str) -> m.Transition:
    if isinstance(node, MappingNode):
        keys = [k for k, _ in node.value if isinstance(k, ScalarNode)]
        if len(node.value) == 1 and keys and "->" in str(keys[0].value):
            # '- Fz > 3 N -> down: now': the ': ' made YAML read a mapping of the line.
            raise r.fail(node, "this transition holds ': ', so YAML read it as a mapping "
                         "(the text before it a key); quote the whole transition", path,
                         "e.g. - \"Fz > 3 N -> down\"")
        pairs = {k: (v, sub) for k, v, sub in r.items(node, path, "a transition")}
        bad = [k for k in pairs if k not in ("when", "goto")]
        for k in bad:
            r.unknown_key(pairs[k][0], k, pairs[k][1], ["when", "goto"], "a transition")
        for k in ("when", "goto"):
            if k not in pairs:
                r.fail(node, f"missing key '{k}' in a transition", join(path, k))
        if bad or len(pairs) - len(bad) < 2:
            raise Skip(path)
        cond = expr_value(r, *pairs["when"], "a condition")
        gnode, gsub = pairs["goto"]
        return r.build(m.Transition, {"condition": cond, "target": r.text(gnode, gsub)},
                       gnode, path)
    text = r.text(node, path, "a transition")
    try:
        cond, target = parse_transition(text, r.pos(node))
        cond = r.table.condition(cond, path)
    except TaskFileError as e:
        raise r.absorb(e, path) from e
    return m.Transition(condition=cond, target=target.name, pos=target.pos)


def _until(r: Reader, node: Node, path: str) -> tuple[m.Transition, ...]:
    return r.each(node, path, "until", _transition)


def _timeout(r: Reader, node: Node, path: str) -> m.Timeout:
    if isinstance(node, MappingNode):
        keys = {"after": Key("after_s", quantity_value(q_of(m.Timeout, "after_s"))),
                "goto": Key("target", text_value)}
        timeout: m.Timeout = r.section(node, path, "timeout", m.Timeout, keys)
        return m.Timeout(after_s=timeout.after_s, target=timeout.target,
                         param_exprs=timeout.param_exprs,
                         pos=r.source.values[join(path, "goto")])
    if not isinstance(node, ScalarNode) or is_null(node):
        raise r.fail(node, f"a timeout is a time and the state it goes to, such as "
                     f"'2 s -> failed' (or {{after: 2 s, goto: failed}}), got {kind_of(node)}",
                     path)
    text = r.text(node, path, "timeout")
    try:
        num, target = parse_timeout(text, r.pos(node))
        if isinstance(num, Num):
            written = num.written if num.written is not None else num.value_si
            q = Quantity(num.value_si, num.dims, num.unit_text, written)
        else:  # an expression of parameters
            value, dims = r.table.fold(num, path)
            source = num.to_text()
            q = Quantity(Sourced(value, source), dims, source, value)
    except TaskFileError as e:
        raise r.absorb(e, path) from e
    why = field_problem(q_of(m.Timeout, "after_s"), q, text.split("->", 1)[0])
    if why is not None:
        raise r.fail(num.pos, why, path)
    return r.build(m.Timeout, {"after_s": q.value_si, "target": target.name}, node, path)


def _condition(r: Reader, node: Node, path: str) -> Expr:
    return expr_value(r, node, path, "a condition")


def _fail_if(r: Reader, node: Node, path: str) -> tuple[Expr, ...]:
    return r.each(node, path, "fail_if", _condition)


def _store(r: Reader, node: Node, path: str) -> m.Store:
    text = r.text(node, path, "a store")
    try:
        return read_store(text, r.pos(node), path, r.table)
    except TaskFileError as e:
        raise r.absorb(e, path) from e


def _stores(r: Reader, node: Node, path: str) -> tuple[m.Store, ...]:
    return r.each(node, path, "store", _store)


_STATE = {
    "description": Key("description", text_value, required=False),
    "run": Key("run", lambda r, n, p: _read_run(r, n, p), required=False),
    # A state that runs an element may leave its constraints to the element.
    "constraints": Key("constraints", _constraints, required=False),
    "free": Key("free", lambda r, n, p: _free(r, n, p), required=False),
    "until": Key("transitions", _until, required=False),
    "timeout": Key("timeout", _timeout, required=False),
    "fail_if": Key("fail_if", _fail_if, required=False),
    "on_failure": Key("on_failure", text_value, required=False),
    "store": Key("stores", _stores, required=False),
}


def _free(r: Reader, node: Node, path: str) -> tuple[str, ...]:
    """The outputs a state or an element leaves free: a list of names, even of one."""
    if isinstance(node, ScalarNode) and node.value:
        raise r.fail(node, f"free is a list of outputs, got {node.value!r}", path,
                     f"write free: [{node.value}]")
    return tuple(names_value(r, node, path))


def _read_run(r: Reader, node: Node, path: str) -> m.ElementRun:
    from dsl.yaml.elements import read_run  # dsl.yaml.elements builds on this module

    return read_run(r, node, path)


def read_state(r: Reader, node: Node, path: str, name: str) -> m.State:
    return r.section(node, path, f"state '{name}'", m.State, _STATE)
