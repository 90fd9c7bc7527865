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
  force limit is flagged by an editor as a misspelt key is);
- the model's docstrings, as ``description``, so that an editor shows them as help.

The few surface forms read by hand-written readers (a transition's ``{when, goto}``, the
two values of ``uniform``) are marked where they are built.
"""

from __future__ import annotations

import inspect
import re
import types
from functools import cache
from typing import Annotated, Any, Literal, Union, get_args, get_origin

from pydantic.fields import FieldInfo

from dsl import model as m
from dsl.elements import ElementStep
from dsl.expression_tree import Expr
from dsl.fields import Q, field_q, q_of
from dsl.trees import TreeNode
from dsl.units import DIMENSIONLESS, UNITS, Dims, dims_words, div, mul
from dsl.yaml.states import _MODE_KEYS
from dsl.yaml.writer import SECTIONS

SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"

_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
# Longest symbols first, so that "mm" is tried before "m"; a symbol ends at a non-letter.
_SYMBOL = "|".join(sorted(map(re.escape, UNITS), key=len, reverse=True))
_UNIT_TOKEN = rf"\s*(?:(?:{_SYMBOL})(?![A-Za-z])|1|\^\s*-?\d+|[*/()])"
_NAME = r"[A-Za-z_][A-Za-z0-9_]*"
_PLAIN = {int: "integer", float: "number", str: "string", bool: "boolean"}


def _doc(obj: Any) -> str:
    """The first paragraph of a docstring, on one line."""
    text = inspect.getdoc(obj) or ""
    return " ".join(text.split("\n\n", 1)[0].split())


@cache
def _symbols(dims: Dims) -> str:
    return "|".join(sorted((re.escape(u) for u, (_, d) in UNITS.items() if d == dims),
                           key=len, reverse=True))


_BASE = sorted({d for _, d in UNITS.values()})


@cache
def _product(dims: Dims) -> tuple[str, ...]:
    """Spellings of ``dims`` as one symbol or a product of two (``N``, ``N m``, ``N*m``)."""
    out = [f"(?:{_symbols(dims)})(?![A-Za-z])"] if _symbols(dims) else []
    out += [rf"(?:{_symbols(a)})(?:\s*\*\s*|\s+)(?:{_symbols(b)})(?![A-Za-z])"
            for a in _BASE for b in _BASE if mul(a, b) == dims]
    return tuple(out)


def _divisor(dims: Dims) -> str | None:
    """A symbol of ``dims``, or a product of two in parentheses: ``s``, ``(N m)``."""
    single = _symbols(dims)
    products = _product(dims)[1 if single else 0:]
    alts = ([f"(?:{single})(?![A-Za-z])"] if single else []) + (
        [rf"\(\s*(?:{'|'.join(products)})\s*\)"] if products else [])
    return f"(?:{'|'.join(alts)})" if alts else None


@cache
def unit_pattern(dims: Dims) -> str:
    """A regex of the unit spellings of ``dims``: a symbol or a product of two, divided
    by at most two symbols (the last may be a product in parentheses): ``N``, ``N m``,
    ``mm/s/N``, ``deg/s/(N m)``, ``1/s``, ``/s``. Rarer spellings the reader takes
    (powers, longer chains) are not in it, so an editor may flag them."""
    products = {mul(a, b) for a in _BASE for b in [*_BASE, DIMENSIONLESS]}
    divisors = {d: f for d in products if (f := _divisor(d)) is not None}
    alts = [*_product(dims)]
    for a in products:
        numerator = "|".join(_product(a))
        for b, fb in divisors.items():
            if numerator and div(a, b) == dims:
                alts.append(rf"(?:{numerator})\s*/\s*{fb}")
            for c, fc in divisors.items():
                if numerator and _symbols(b) and div(div(a, b), c) == dims:
                    alts.append(rf"(?:{numerator})\s*/\s*(?:{_symbols(b)})\s*/\s*{fc}")
    alts += [rf"(?:1\s*)?/\s*{fb}" for b, fb in divisors.items()
             if div(DIMENSIONLESS, b) == dims]
    return "|".join(f"(?:{a})" for a in alts)


# A parameter expression (dsl.params): starts with a name (`push_force`, `-speed`,
# `(a + b)`), or joins a name to a quantity with + - * (`2 * speed`, `f + 5 N`). Its
# dimension is checked by the reader, not by the schema.
PARAM_EXPR = {"type": "string",
              "pattern": rf"^\s*[-(\s]*{_NAME}|[-+*]\s*\(?\s*{_NAME}",
              "description": "an expression of parameters, e.g. 'push_force + 5 N'"}


def quantity_schema(dims: Dims | None, what: str = "") -> dict[str, Any]:
    """A quantity string: a number and a unit of ``dims`` (None: the output's dimension),
    or an expression of parameters."""
    plain = _plain_quantity(dims, what)
    return {"description": plain.pop("description"), "anyOf": [plain, PARAM_EXPR]}


def _plain_quantity(dims: Dims | None, what: str = "") -> dict[str, Any]:
    if dims == DIMENSIONLESS:
        return {"description": f"{what}a plain number",
                "anyOf": [{"type": "number"},
                          {"type": "string", "pattern": rf"^\s*{_NUMBER}\s*$"}]}
    if dims is None:
        return {"type": "string", "pattern": rf"^\s*{_NUMBER}(?:{_UNIT_TOKEN})+\s*$",
                "description": f"{what}a quantity with a unit, in the unit of the output it "
                               "acts on"}
    # The pattern of a dimension is long: it is written once, under $defs (see task_schema).
    return {"$ref": f"#/$defs/{_def_name(dims)}",
            "description": f"{what}a quantity with a unit, {dims_words(dims)}"}


def _def_name(dims: Dims) -> str:
    return "quantity_" + "_".join(str(e).replace("-", "m") for e in dims)


def _unit_defs(schema: Any) -> dict[str, Any]:
    """The ``$defs`` entry of every dimension a ``$ref`` in ``schema`` names."""
    refs: set[str] = set()

    def walk(node: Any) -> None:
        if isinstance(node, dict):
            ref = node.get("$ref", "")
            if isinstance(ref, str) and ref.startswith("#/$defs/quantity_"):
                refs.add(ref.rsplit("/", 1)[1])
            for v in node.values():
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)

    walk(schema)
    out = {}
    for name in sorted(refs):
        e = [int(x.replace("m", "-")) for x in name.removeprefix("quantity_").split("_")]
        dims = (e[0], e[1], e[2], e[3])
        out[name] = {"type": "string",
                     "pattern": rf"^\s*{_NUMBER}\s*(?:{unit_pattern(dims)})\s*$"}
    return out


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


def _union_members(ann: Any) -> tuple[type[m.Node], ...]:
    """The classes of a discriminated union (``Annotated[Union[...], Field(...)]``)."""
    if get_origin(ann) is Annotated:
        ann = get_args(ann)[0]
    return tuple(a for a in get_args(ann) if isinstance(a, type) and issubclass(a, m.Node))


def _tag(cls: type[m.Node], field: str) -> str:
    """The ``kind``/``mode`` name of one member of a discriminated union."""
    return str(cls.model_fields[field].default)


def _key(cls: type[m.Node], field: str) -> str:
    """The YAML key of a field: its Q's key (``setpoint_si`` of a force mode: ``force``)."""
    q = field_q(cls, field)
    return q.key if q is not None else field


def _one_key(key: str, value: dict[str, Any], description: str,
             extra: dict[str, Any] | None = None) -> dict[str, Any]:
    return {"type": "object", "description": description,
            "properties": {key: value, **(extra or {})}, "required": [key],
            "additionalProperties": False}


class _Builder:
    def section(self, cls: type[m.Node]) -> dict[str, Any]:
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

    def field(self, owner: type[m.Node], field: str, info: FieldInfo) -> dict[str, Any]:
        ann = _strip_optional(info.annotation)
        if owner is m.Task and field == "outputs":
            return self.outputs()
        return self.of_type(ann, field, field_q(owner, field))

    def of_type(self, ann: Any, field: str, q: Q | None = None) -> dict[str, Any]:
        origin = get_origin(ann)
        if isinstance(ann, type) and ann in SECTIONS:
            return self.section(ann)
        if ann == m.Transform:
            return self.transform()
        if ann == m.Constraint:
            return self.constraint()
        if ann == Expr:
            return {"type": "string", "description": "a condition, e.g. 'Fz > 5 N', or the "
                    "learned snap test of a model file: 'snap(model=\"models/snap.json\")'"}
        if ann is m.Distribution:
            return self.distribution()
        if ann is m.FrameSpec:
            return self.frame()
        if ann is m.Transition:
            return self.transition()
        if ann is m.Timeout:
            return self.timeout()
        if ann is m.Store:  # dsl.stored reads the text
            return {"type": "string", "description": _doc(m.Store),
                    "pattern": rf"^\s*{_NAME}\s*=.+$"}
        if ann is m.ElementRun:
            return {"description": _doc(m.ElementRun), "anyOf": [
                {"type": "string", "pattern": rf"^\s*{_NAME}\s*->\s*{_NAME}\s*$",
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
                               "pattern": rf"^\s*{_NUMBER}(?:{_UNIT_TOKEN})*\s*$"},
                              PARAM_EXPR]}
        if origin is dict:
            value = self.of_type(get_args(ann)[1], field)
            out = {"type": "object", "additionalProperties": value}
            if get_args(ann)[1] is m.Param:
                out["propertyNames"] = {"pattern": rf"^{_NAME}$"}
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
        kinds = get_args(m.Distribution.model_fields["kind"].annotation)
        alternatives = []
        for kind in kinds:
            if kind == "fixed":
                alternatives.append(quantity_schema(None, "fixed: "))
                continue
            # Two values each (yaml_front._distribution): [low, high] or [mean, std].
            pair = {"type": "array", "items": quantity_schema(None), "minItems": 2,
                    "maxItems": 2}
            alternatives.append(_one_key(kind, pair, f"{kind} distribution"))
        return {"description": _doc(m.Distribution), "anyOf": alternatives}

    def frame(self) -> dict[str, Any]:
        sources = get_args(m.FrameSpec.model_fields["source"].annotation)
        return {"description": _doc(m.FrameSpec),
                "oneOf": [_one_key(s, {"type": "string"}, f"a frame of the {s}")
                          for s in sources]}

    def transform(self) -> dict[str, Any]:
        alternatives = []
        for cls in _union_members(m.Transform):
            kind = _tag(cls, "kind")
            extra = ({"uncertain": {"type": "boolean", "description": "coordinates of this "
                                    "transform are uncertainty coordinates"}}
                     if "uncertain" in cls.model_fields else None)
            alternatives.append(_one_key(kind, self.transform_body(cls), _doc(cls), extra))
        return {"description": "one transform of a chain link", "oneOf": alternatives}

    def transform_body(self, cls: type[m.Node]) -> dict[str, Any]:
        if cls is m.Translate:
            axes = get_args(m.AxisCoord.model_fields["axis"].annotation)
            coord = {"type": "string", "pattern": rf"^\s*-?\s*{_NAME}\s*$",
                     "description": "the coordinate along this axis; '-name' for -1"}
            return {"type": "object", "properties": dict.fromkeys(axes, coord),
                    "minProperties": 1, "additionalProperties": False}
        if cls is m.RotateZYX:
            return self.of_type(cls.model_fields["coords"].annotation, "coords")
        fields = {f: i for f, i in cls.model_fields.items()
                  if f not in ("kind", "pos", "param_exprs")}
        return {"type": "object", "additionalProperties": False,
                "properties": {q_of(cls, f).key: self.of_type(i.annotation, f, q_of(cls, f))
                               for f, i in fields.items()}}

    def constraint(self) -> dict[str, Any]:
        alternatives: list[dict[str, Any]] = []
        for cls in _union_members(m.Constraint):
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
        short = {"type": "string", "pattern": rf"->\s*{_NAME}\s*$",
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
                 "pattern": rf"^\s*(?:{_NUMBER}(?:{_UNIT_TOKEN})+|[^>]*?{_NAME}[^>]*?)\s*->\s*"
                            rf"{_NAME}\s*$",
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
            "$defs": {**_unit_defs(body), "tree_node": _TREE_NODE}}


__all__ = ["SCHEMA_DIALECT", "quantity_schema", "task_schema"]
