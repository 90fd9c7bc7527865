"""The one table of quantity fields: each field's dimension, key, noun and range, on the model.

A quantity field of :mod:`dsl.model` carries a :class:`Q` in its ``Annotated`` metadata::

    max_force_n: Annotated[float, Q(FORCE, "force", "a force limit", above=0, upto=1000)]

Everything that reads, writes or checks the field derives from that one entry: the YAML and
``.task`` readers and writers (the key, the dimension, which keys are required), the JSON
Schema (the unit pattern), the builder (the dimension of its argument), and the range check,
which both syntaxes and the builder report with one message
(``1e999 N is out of range; a force limit is above 0 N and at most 1000 N``). The model validates
the range too, so a task built any other way (a snapshot, ``model_validate``) cannot hold a
value out of it: no number can turn a safety limit off.

``dims`` None marks a quantity whose dimension is the output's it acts on (a setpoint is a
length for ``z``, an angle for ``psi``); such fields are only required to be finite here and
are checked against their output by ``dsl.checks``.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any, get_args, get_origin

from pydantic import BaseModel, GetCoreSchemaHandler
from pydantic_core import PydanticCustomError, core_schema

from dsl.units import Dims, dims_unit, format_quantity

PHYSICS_STEP_S = 0.001
"""The physics timestep [s] the language assumes: the simulator pins every model to it
(``sim.physics.TIMESTEP_S``), and a control period must be a whole number of it. It is a
fact of the simulator, stated here because ``check`` must refuse what ``run`` would."""


class Sourced(float):
    """A quantity value folded from a parameter expression, with the expression's text.

    Readers and the builder give such a float to a model field; :class:`dsl.node.Node`
    records ``source`` in its ``param_exprs`` and keeps a plain float, so the runtime
    stays numeric and the writers can write the names back.
    """

    source: str

    def __new__(cls, value: float, source: str) -> Sourced:
        obj = super().__new__(cls, value)
        obj.source = source
        return obj


@dataclass(frozen=True)
class Q:
    """A quantity field: dimension (None: the output's), its key in both syntaxes, its noun.

    The range: ``above`` (excluded) or ``least`` (included) below, ``upto`` (included)
    above, all SI; ``step``: the value is a whole number of it. Every value is finite.
    ``renamed``: keys this field had before, refused with a "did you mean" naming ``key``.
    ``doc``: what the quantity does, in a sentence (the schema's description).
    """

    dims: Dims | None
    key: str
    what: str
    above: float | None = None
    least: float | None = None
    upto: float | None = None
    step: float | None = None
    renamed: tuple[str, ...] = ()
    doc: str = ""
    example: str = ""

    def example_words(self) -> str:
        """What a value looks like, for a message: ``"a quantity such as '10 N'"``; for a
        field in its output's units, the ``example`` it gives."""
        if self.example:
            return f"a quantity such as {self.example}"
        if self.dims is not None:
            return f"a quantity such as '10 {dims_unit(self.dims)}'"
        return "a quantity with its unit, such as '10 mm'"

    def show(self, value_si: float) -> str:
        return format_quantity(value_si, self.dims) if self.dims is not None else repr(value_si)

    def range_words(self) -> str:
        """``"above 0 N and at most 1000 N"``, ``"between 0 s and 10 s"``, ``"at least 0 N"``,
        ``"a finite number"``."""
        if self.above is not None and self.upto is not None:  # the low end excluded
            return f"above {self.show(self.above)} and at most {self.show(self.upto)}"
        if self.least is not None and self.upto is not None:
            return f"between {self.show(self.least)} and {self.show(self.upto)}"
        if self.above == 0 and self.dims is None:
            return "positive"
        if self.above is not None:
            return f"above {self.show(self.above)}"
        if self.least is not None:
            return f"at least {self.show(self.least)}"
        if self.upto is not None:
            return f"at most {self.show(self.upto)}"
        return "a finite number"

    def problem(self, value_si: float | tuple[float, ...], written: str) -> str | None:
        """Why ``value_si`` (written ``written``; a tuple: each value) is no value of this
        field; None if it is."""
        values = value_si if isinstance(value_si, tuple) else (value_si,)
        for v in values:
            out = (not math.isfinite(v)
                   or (self.above is not None and v <= self.above)
                   or (self.least is not None and v < self.least)
                   or (self.upto is not None and v > self.upto))
            if out:
                return f"{written} is out of range; {self.what} is {self.range_words()}"
            if self.step is not None and abs(v / self.step - round(v / self.step)) > 1e-9:
                return (f"{written} is not a whole number of physics steps "
                        f"({self.show(self.step)}); {self.what} is a multiple of it")
        return None

    def __get_pydantic_core_schema__(self, source: Any, handler: GetCoreSchemaHandler
                                     ) -> core_schema.CoreSchema:
        def check(value: Any) -> Any:
            if value is None:
                return value
            why = self.problem(value, self.show_any(value))
            if why is not None:
                raise PydanticCustomError("quantity_range", why)
            return value
        return core_schema.no_info_after_validator_function(check, handler(source))

    def show_any(self, value: Any) -> str:
        if isinstance(value, tuple):
            return ", ".join(self.show(v) for v in value)
        return self.show(value)


def field_q(model: type[BaseModel], field: str) -> Q | None:
    """The :class:`Q` of ``model.field``, or None when it is not a quantity field."""
    info = model.model_fields[field]
    return next((q for q in info.metadata if isinstance(q, Q)), None)


def quantity_fields(model: type[BaseModel]) -> Iterator[tuple[str, Q]]:
    """(model field, Q) of every quantity field of ``model``, in declaration order."""
    for name in model.model_fields:
        q = field_q(model, name)
        if q is not None:
            yield name, q


def keyed(model: type[BaseModel]) -> dict[str, tuple[str, Q]]:
    """Key -> (model field, Q) of ``model``'s single-valued quantity fields (``key value``
    in both syntaxes); a list of quantities (``home``, ``xyz``) has a reader of its own."""
    return {q.key: (name, q) for name, q in quantity_fields(model)
            if not _is_tuple(model.model_fields[name].annotation)}


def q_of(model: type[BaseModel], field: str) -> Q:
    """The :class:`Q` of a field known to be a quantity field."""
    q = field_q(model, field)
    assert q is not None, f"{model.__name__}.{field} is not a quantity field"
    return q


def _is_tuple(ann: Any) -> bool:
    return ann is tuple or get_origin(ann) is tuple or any(
        get_origin(a) is tuple for a in get_args(ann))


def required(model: type[BaseModel], field: str) -> bool:
    """True when a task file must give ``field`` (it has no default)."""
    return model.model_fields[field].is_required()


def default(model: type[BaseModel], field: str) -> Any:
    """The default of ``field`` (None for a required field)."""
    info = model.model_fields[field]
    return None if info.is_required() else info.default


def renamed_key(model: type[BaseModel], key: str) -> str | None:
    """The key that replaced the old key ``key`` of ``model``, if it is one."""
    return next((q.key for _, q in quantity_fields(model) if key in q.renamed), None)


__all__ = ["PHYSICS_STEP_S", "Q", "Sourced", "default", "field_q", "keyed", "q_of",
           "quantity_fields", "renamed_key", "required"]
