"""The JSON Schema (draft 2020-12) of the YAML task format, generated, never hand-written.

The schema describes the YAML surface an editor sees (quantity strings such as
``"60 N"``, ``hold``, ``"COND -> STATE"``, ``{uniform: [lo, hi]}``), not the SI model.
It is built from three sources so that it cannot drift from the reader:

- the YAML front end's key tables (``dsl.yaml.writer.SECTIONS``): which keys a section
  has, which are required, which model field each fills;
- the model's types: a ``Literal`` gives an enum (frame sources, final kinds,
  distribution kinds), a transform or constraint union gives its alternatives (each
  named by its ``kind`` or ``mode``), a field's :class:`dsl.fields.Q` its dimension, and
  the dimension the units a quantity may be written in (a ``pattern``: ``60 kg`` for a
  force limit is flagged by an editor as a misspelt key is; ``dsl.quantity_schema``);
- the model's docstrings, as ``description``, so that an editor shows them as help.

The few surface forms read by hand-written readers (a transition's ``{when, goto}``, the
two values of ``uniform``) are marked where they are built.
"""

from __future__ import annotations

import inspect
import types
from typing import Annotated, Any, Literal, Union, get_args, get_origin

from pydantic.fields import FieldInfo

from dsl import model as m
from dsl.chains import AxisCoord, FrameSpec, RotateZYX, Transform, Translate
from dsl.control_modes import Constraint
from dsl.elements import ElementStep
from dsl.expression_tree import Expr
from dsl.fields import Q, field_q, q_of
from dsl.node import Node
from dsl.quantity_schema import NAME, NUMBER, PARAM_EXPR, UNIT_TOKEN, quantity_schema, unit_defs
from dsl.scene_spec import Distribution
from dsl.trees import TreeNode
from dsl.yaml.states import _MODE_KEYS
from dsl.yaml.writer import SECTIONS

SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"

_PLAIN = {int: "integer", float: "number", str: "string", bool: "boolean"}


def _doc(obj: Any) -> str:
    """The first paragraph of a docstring, on one line."""
    text = inspect.getdoc(obj) or ""
    return " ".join(text.split("\n\n", 1)[0].split())


def _of(q: Q | None, what: str = "") -> dict[str, Any]:
    out = quantity_schema(q.dims if q is not None else None, what)
    if q is not None:
        doc = f"{q.doc[:1].upper()}{q.doc[1:]}: " if q.doc else ""
        out["description"] = f"{doc}{out['description']}; {q.what} is {q.range_words()}"
    return out


def _strip_optional(ann: Any) -> Any:
    if get_origin(ann) in (Union, types.UnionType):
        args = [a for a in get_args(ann) if a is not type(None)]
        if len(args) == 1:
            return args[0]
    return ann


def _union_members(ann: Any) -> tuple[type[Node], ...]:
    """The classes of a discriminated union (``Annotated[Union[...], Field(...)]``)."""
    if get_origin(ann) is Annotated:
        ann = get_args(ann)[0]
    return tuple(a for a in get_args(ann) if isinstance(a, type) and issubclass(a, Node))


def _tag(cls: type[Node], field: str) -> str:
    """The ``kind``/``mode`` name of one member of a discriminated union."""
    return str(cls.model_fields[field].default)


def _key(cls: type[Node], field: str) -> str:
    """The YAML key of a field: its Q's key (``setpoint_si`` of a force mode: ``force``)."""
    q = field_q(cls, field)
    return q.key if q is not None else field


def _one_key(key: str, value: dict[str, Any], description: str,
             extra: dict[str, Any] | None = None) -> dict[str, Any]:
    return {"type": "object", "description": description,
            "properties": {key: value, **(extra or {})}, "required": [key],
            "additionalProperties": False}


class _Builder:
    def section(self, cls: type[Node]) -> dict[str, Any]:
        """A section read by a key table: its keys, the required ones, nothing else."""
        props: dict[str, Any] = {}
        required = []
        for key, spec in SECTIONS[cls].items():
            info = cls.model_fields[spec.field]
            props[key] = self.field(cls, spec.field, info)
            if spec.required:
                required.append(key)
        out: dict[str, Any] = {"type": "object", "description": _doc(cls), "properties": props,
                               "additionalProperties": False}
        if required:
            out["required"] = required
        return out

    def field(self, owner: type[Node], field: str, info: FieldInfo) -> dict[str, Any]:
        ann = _strip_optional(info.annotation)
        if owner is m.Task and field == "outputs":
            return self.outputs()
        return self.of_type(ann, field, field_q(owner, field))

    def of_type(self, ann: Any, field: str, q: Q | None = None) -> dict[str, Any]:
        origin = get_origin(ann)
        if isinstance(ann, type) and ann in SECTIONS:
            return self.section(ann)
        if ann == Transform:
            return self.transform()
        if ann == Constraint:
            return self.constraint()
        if ann == Expr:
            return {"type": "string", "description": "a condition, e.g. 'Fz > 5 N', or the "
                    "learned snap test of a model file: 'snap(model=\"models/snap.json\")'"}
        if ann is Distribution:
            return self.distribution()
        if ann is FrameSpec:
            return self.frame()
        if ann is m.Transition:
            return self.transition()
        if ann is m.Timeout:
            return self.timeout()
        if ann is m.Store:  # dsl.stored reads the text
            return {"type": "string", "description": _doc(m.Store),
                    "pattern": rf"^\s*{NAME}\s*=.+$"}
        if ann is m.ElementRun:
            return {"description": _doc(m.ElementRun), "anyOf": [
                {"type": "string", "pattern": rf"^\s*{NAME}\s*->\s*{NAME}\s*$",
                 "description": "'ELEMENT -> STATE'"},
                {"type": "object", "properties": {"element": {"type": "string"},
                                                  "goto": {"type": "string"}},
                 "required": ["element", "goto"], "additionalProperties": False}]}
        if ann is ElementStep:
            return {"type": "object", "description": _doc(ElementStep), "minProperties": 1,
                    "maxProperties": 1, "additionalProperties": quantity_schema(None)}
        if ann is TreeNode:
            return {"$ref": "#/$defs/tree_node"}
        if _is_belief(ann, field):
            return {"type": "object", "additionalProperties": {"type": "number", "minimum": 0,
                                                               "maximum": 1},
                    "description": "contact state -> probability, summing to 1"}
        if ann is m.Param:
            return {"description": _doc(m.Param),
                    "anyOf": [{"type": "number"},
                              {"type": "string",
                               "pattern": rf"^\s*{NUMBER}(?:{UNIT_TOKEN})*\s*$"},
                              PARAM_EXPR]}
        if origin is dict:
            value = self.of_type(get_args(ann)[1], field)
            out = {"type": "object", "additionalProperties": value}
            if get_args(ann)[1] is m.Param:
                out["propertyNames"] = {"pattern": rf"^{NAME}$"}
            return out
        if origin is tuple:
            args = get_args(ann)
            if len(args) == 2 and args[1] is Ellipsis:
                return {"type": "array", "items": self.of_type(args[0], field, q)}
            return {"type": "array", "prefixItems": [self.of_type(a, field, q) for a in args],
                    "minItems": len(args), "maxItems": len(args), "items": False}
        if origin is Literal:
            return {"enum": list(get_args(ann))}
        if origin in (Union, types.UnionType) and set(get_args(ann)) <= set(_PLAIN):
            # Plain YAML scalars, as written (scene parameters): no units.
            return {"type": sorted({_PLAIN[a] for a in get_args(ann)})}
        if origin in (Union, types.UnionType):
            return {"anyOf": [self.of_type(a, field, q) for a in get_args(ann)]}
        if ann is float:
            if q is None:
                raise TypeError(f"dsl.schema: float field '{field}' has no dsl.fields.Q")
            return _of(q)
        if ann is bool:
            return {"type": "boolean"}
        if ann is int:
            return {"type": "integer"}
        if ann is str:
            return {"type": "string"}
        raise TypeError(f"dsl.schema has no YAML form for field '{field}' of type {ann!r}")

    # --- surface forms of the hand-written readers ---------------------------------------

    def outputs(self) -> dict[str, Any]:
        named = {"type": "object", "minProperties": 1, "maxProperties": 1,
                 "additionalProperties": {"type": "string"},
                 "description": "'name: expression' of feature coordinates"}
        return {"type": "array", "description": _doc(m.Output),
                "items": {"anyOf": [{"type": "string", "description": "a feature coordinate"},
                                    named]}}

    def distribution(self) -> dict[str, Any]:
        kinds = get_args(Distribution.model_fields["kind"].annotation)
        alternatives = []
        for kind in kinds:
            if kind == "fixed":
                alternatives.append(quantity_schema(None, "fixed: "))
                continue
            # Two values each (yaml_front._distribution): [low, high] or [mean, std].
            pair = {"type": "array", "items": quantity_schema(None), "minItems": 2,
                    "maxItems": 2}
            alternatives.append(_one_key(kind, pair, f"{kind} distribution"))
        return {"description": _doc(Distribution), "anyOf": alternatives}

    def frame(self) -> dict[str, Any]:
        sources = get_args(FrameSpec.model_fields["source"].annotation)
        return {"description": _doc(FrameSpec),
                "oneOf": [_one_key(s, {"type": "string"}, f"a frame of the {s}")
                          for s in sources]}

    def transform(self) -> dict[str, Any]:
        alternatives = []
        for cls in _union_members(Transform):
            kind = _tag(cls, "kind")
            extra = ({"uncertain": {"type": "boolean", "description": "coordinates of this "
                                    "transform are uncertainty coordinates"}}
                     if "uncertain" in cls.model_fields else None)
            alternatives.append(_one_key(kind, self.transform_body(cls), _doc(cls), extra))
        return {"description": "one transform of a chain link", "oneOf": alternatives}

    def transform_body(self, cls: type[Node]) -> dict[str, Any]:
        if cls is Translate:
            axes = get_args(AxisCoord.model_fields["axis"].annotation)
            coord = {"type": "string", "pattern": rf"^\s*-?\s*{NAME}\s*$",
                     "description": "the coordinate along this axis; '-name' for -1"}
            return {"type": "object", "properties": dict.fromkeys(axes, coord),
                    "minProperties": 1, "additionalProperties": False}
        if cls is RotateZYX:
            return self.of_type(cls.model_fields["coords"].annotation, "coords")
        fields = {f: i for f, i in cls.model_fields.items()
                  if f not in ("kind", "pos", "param_exprs")}
        return {"type": "object", "additionalProperties": False,
                "properties": {q_of(cls, f).key: self.of_type(i.annotation, f, q_of(cls, f))
                               for f, i in fields.items()}}

    def constraint(self) -> dict[str, Any]:
        alternatives: list[dict[str, Any]] = []
        for cls in _union_members(Constraint):
            mode = _tag(cls, "mode")
            fields = {_key(cls, f): (f, i) for f, i in cls.model_fields.items()
                      if f not in ("mode", "pos", "param_exprs", "expr", "partner",
                                   "profile_pos")}
            props: dict[str, Any] = {}
            for key in _MODE_KEYS[mode]:
                if key == "spiral":  # {spiral: y, ...}: the spiral's second output
                    props[key] = {"type": "string", "description": "the second output of "
                                  "the spiral's plane"}
                elif key in fields:
                    f, info = fields[key]
                    props[key] = self.of_type(_strip_optional(info.annotation), f,
                                              field_q(cls, f))
                elif key == mode and set(fields) - set(_MODE_KEYS[mode]):
                    # The mode's own fields sit under its key: {compliant: {stiffness: ...}}.
                    inner = {k: self.of_type(_strip_optional(i.annotation), f, field_q(cls, f))
                             for k, (f, i) in fields.items()}
                    need = [k for k, (_, i) in fields.items() if i.is_required()]
                    props[key] = {"type": "object", "properties": inner, "required": need,
                                  "additionalProperties": False}
                else:
                    props[key] = {"const": True}
            alternatives.append({"type": "object", "description": _doc(cls),
                                 "properties": props, "required": [mode],
                                 "additionalProperties": False})
            if mode == "hold":
                alternatives.append({"const": "hold", "description": _doc(cls)})
        return {"description": "a constraint on one output: 'hold' or {mode: setpoint, ...}",
                "oneOf": alternatives}

    def transition(self) -> dict[str, Any]:
        # The long form's keys are those of yaml_states._transition.
        long = {"type": "object", "properties": {"when": {"type": "string"},
                                                 "goto": {"type": "string"}},
                "required": ["when", "goto"], "additionalProperties": False}
        short = {"type": "string", "pattern": rf"->\s*{NAME}\s*$",
                 "description": "'CONDITION -> STATE', e.g. 'Fz > 3 N -> done' or "
                                "'snap(model=\"models/snap.json\") -> seat' (a model file "
                                "relative to the task file)"}
        return {"description": _doc(m.Transition), "anyOf": [short, long]}

    def timeout(self) -> dict[str, Any]:
        # The long form's keys are those of yaml_states._timeout.
        long = {"type": "object", "properties": {"after": _of(q_of(m.Timeout, "after_s")),
                                                 "goto": {"type": "string"}},
                "required": ["after", "goto"], "additionalProperties": False}
        short = {"type": "string",
                 "pattern": rf"^\s*(?:{NUMBER}(?:{UNIT_TOKEN})+|[^>]*?{NAME}[^>]*?)\s*->\s*"
                            rf"{NAME}\s*$",
                 "description": "'TIME -> STATE', e.g. '3 s -> failed'"}
        return {"description": _doc(m.Timeout), "anyOf": [short, long]}


def _is_belief(ann: Any, field: str) -> bool:
    """The tree's initial belief: plain probabilities, no units."""
    return field == "initial_belief" and get_origin(ann) is dict


_TREE_NODE = {
    "type": "object", "description": _doc(TreeNode),
    "properties": {"element": {"type": "string"}, "result": {"enum": ["success", "failure"]},
                   "branches": {"type": "object",
                                "additionalProperties": {"$ref": "#/$defs/tree_node"}}},
    "additionalProperties": False,
}


def task_schema() -> dict[str, Any]:
    """The JSON Schema of a YAML task file, as a JSON-ready dict."""
    body = _Builder().section(m.Task)
    return {"$schema": SCHEMA_DIALECT, "title": "snapfit YAML task file", **body,
            "$defs": {**unit_defs(body), "tree_node": _TREE_NODE}}


__all__ = ["SCHEMA_DIALECT", "task_schema"]
