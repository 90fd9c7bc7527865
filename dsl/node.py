"""The base of every task-model node: frozen, unknown fields rejected, source position kept.

Every node keeps its source position in ``pos`` (excluded from JSON and from equality, so a
task parsed from YAML equals the same task parsed from ``.task``), and the parameter
expression each parameterised quantity was written as in ``param_exprs`` (see
docs/architecture.md, "Parameters"). The task model (``dsl.model``) and its sections
(``dsl.robot_spec``, ``dsl.scene_spec``, ``dsl.chains``, ``dsl.control_modes``,
``dsl.estimators``, ``dsl.elements``, ``dsl.trees``) all build on :class:`Node`.
"""

from __future__ import annotations

from typing import Any, ClassVar

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    SerializerFunctionWrapHandler,
    model_serializer,
    model_validator,
)

from dsl.errors import SourcePos
from dsl.fields import Sourced


class Node(BaseModel):
    """Base of every task-model node: frozen, unknown fields rejected, source position kept.

    ``param_exprs``: the parameter expression each parameterised quantity field was written
    as (field -> text such as ``"push_force + 5 N"``; a list element: ``"home_q_rad[2]"``);
    the field itself holds the folded SI value, which is all the runtime reads. Readers
    and the builder hand such a value in as a :class:`dsl.fields.Sourced` float, which is
    recorded here; the writers write the text back (see docs/architecture.md,
    "Parameters"). Omitted from JSON when empty, so a task without parameters keeps its
    golden form.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")
    pos: SourcePos | None = Field(default=None, exclude=True, repr=False)
    param_exprs: dict[str, str] = Field(default_factory=dict, repr=False)
    _omit_if_empty: ClassVar[tuple[str, ...]] = ("param_exprs",)

    @model_validator(mode="before")
    @classmethod
    def _record_sources(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            return data
        found: dict[str, str] = {}
        plain: dict[str, Any] = {}
        for key, value in data.items():
            if isinstance(value, Sourced):
                found[key] = value.source
                plain[key] = float(value)
            elif isinstance(value, tuple) and any(isinstance(v, Sourced) for v in value):
                found.update({f"{key}[{i}]": v.source for i, v in enumerate(value)
                              if isinstance(v, Sourced)})
                plain[key] = tuple(float(v) if isinstance(v, Sourced) else v for v in value)
        if not found:
            return data
        # Sorted, so that the JSON of one task does not depend on the order it was read in.
        merged = {**data.get("param_exprs", {}), **found}
        return {**data, **plain, "param_exprs": dict(sorted(merged.items()))}

    @model_serializer(mode="wrap")
    def _omit_empty(self, handler: SerializerFunctionWrapHandler) -> Any:
        data = handler(self)
        if isinstance(data, dict):
            for key in self._omit_if_empty:
                if key in data and not data[key]:
                    del data[key]
            if "param_exprs" in data:  # after the values it explains
                data["param_exprs"] = data.pop("param_exprs")
        return data

    def src(self, field: str) -> str | None:
        """The parameter expression ``field`` was written as, or None (a plain value)."""
        return self.param_exprs.get(field)

    def __eq__(self, other: object) -> bool:
        if type(self) is not type(other):
            return NotImplemented
        assert isinstance(other, Node)
        return self.model_dump(mode="json") == other.model_dump(mode="json")

    def __hash__(self) -> int:
        return hash(self.model_dump_json())
