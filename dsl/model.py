"""The task model: one validated, frozen description of an assembly task.

Both front ends (``dsl.yaml.front`` for YAML, ``dsl.text.front`` for the compact ``.task``
syntax) and the library API build these objects; everything downstream (solver, runtime,
CLI) reads only them. Every node keeps its source position in ``pos`` (excluded from JSON
and from equality, so a task parsed from YAML equals the same task parsed from ``.task``).

All quantities are SI floats, their unit in the field name: ``_m``, ``_rad``, ``_s``,
``_n`` (newton), ``_nm`` (newton metre), ``_per_s``. Quantities whose unit depends on the
output they act on (a setpoint is metres for ``z`` but radians for ``psi``) are plain
``_si`` floats, checked against the output's dimension by ``dsl.checks``.

Each quantity field carries a :class:`dsl.fields.Q` in its ``Annotated`` metadata: its
dimension, its key in both task syntaxes, its noun in messages and its range. That entry is
the one table the readers, writers, schema, checks and builder derive from (see
``dsl.fields`` and docs/architecture.md, "Adding a keyed quantity").

The top-level :class:`Task` mirrors the file's sections. This module holds the task, its
outputs, states and their exits, the default gains and the parameters; the other sections
are models of their own, on the same base :class:`dsl.node.Node`: the robot
(``dsl.robot_spec``), the scene and its sensor (``dsl.scene_spec``), frames and chains
(``dsl.chains``), the control modes of a constraint (``dsl.control_modes``), estimators,
task elements and trees (``dsl.estimators``, ``dsl.elements``, ``dsl.trees``). New
sections are added as new optional fields; the front ends map a section name to a field,
so an old file stays valid.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Annotated, Any, ClassVar, Literal

from pydantic import Field, PrivateAttr, field_serializer

from dsl import units as u
from dsl.chains import Chain, Fixed, FrameSpec, RotateZYX, Translate
from dsl.control_modes import POSITION_GAIN, Constraint
from dsl.estimators import Estimator
from dsl.expression_tree import Expr
from dsl.fields import Q
from dsl.node import Node
from dsl.robot_spec import Limits, RobotSpec
from dsl.scene_spec import Distribution, SceneSpec, SensorSpec
from dsl.source_map import SourceMap
from dsl.trees import TaskTree


class Output(Node):
    """A controlled output: a feature coordinate or an expression of feature coordinates."""

    expr: Expr

    @field_serializer("expr")
    def _expr_text(self, expr: Expr) -> str:
        return expr.to_text()


# --- states ------------------------------------------------------------------------------


class Transition(Node):
    """``until <condition> -> <target>``: checked every tick, in the order written."""

    condition: Expr
    target: str

    @field_serializer("condition")
    def _cond_text(self, cond: Expr) -> str:
        return cond.to_text()


class Timeout(Node):
    """Leave for ``target`` when the state has lasted ``after_s`` [s]."""

    after_s: Annotated[float, Q(u.TIME, "after", "a timeout", above=0, upto=86_400.0)]
    target: str


class Store(Node):
    """``store NAME = EXPR``: keep the value of ``expr`` when the state is entered
    (``when="entry"``) or when a transition leaves it (``"exit"``); ``NAME`` is then a
    signal of the task, read by later setpoints and conditions (docs/language.md,
    "Stored values"). Before its first capture it is NaN (every comparison false)."""

    name: str
    expr: Expr
    when: Literal["entry", "exit"] = "entry"

    @field_serializer("expr")
    def _expr_text(self, expr: Expr) -> str:
        return expr.to_text()
class ElementRun(Node):
    """``run ELEMENT -> TARGET``: the state runs a task element (``dsl.elements``) and
    leaves for ``target`` when the element ends (its step, or a stop threshold)."""

    element: str
    target: str


class State(Node):
    """One state of the machine: a constraint per output, its exits, its failure handling.

    ``fail_if`` conditions are guards: when one holds, the state leaves for ``on_failure``.
    Outputs without a constraint are free (left to the damped least squares); ``free`` names
    the ones the author leaves free on purpose (``check`` warns of the others: an output
    left out by mistake drifts). ``stores``: the values kept on entry or exit
    (:class:`Store`).
    """

    description: str = ""
    constraints: dict[str, Constraint] = Field(default_factory=dict)
    free: tuple[str, ...] = ()
    transitions: tuple[Transition, ...] = ()
    timeout: Timeout | None = None
    fail_if: tuple[Expr, ...] = ()
    on_failure: str | None = None
    stores: tuple[Store, ...] = ()
    # Omitted from JSON when None, so a state without an element keeps its golden form.
    run: ElementRun | None = None
    _omit_if_empty: ClassVar[tuple[str, ...]] = ("param_exprs", "free", "stores", "run")

    @field_serializer("fail_if")
    def _fail_text(self, conds: tuple[Expr, ...]) -> list[str]:
        return [c.to_text() for c in conds]


class Defaults(Node):
    """The one table of gains used where a constraint does not name its own."""

    position_gain_per_s: Annotated[float, replace(
        POSITION_GAIN, key="position_gain", doc="the gain of position and hold control")]
    force_gain_m_per_s_n: Annotated[float, Q(
        u.FORCE_GAIN, "force_gain", "a force gain", above=0, upto=1.0,
        doc="the gain of force and compliant control on a length output")]
    torque_gain_rad_per_s_nm: Annotated[float, Q(
        u.TORQUE_GAIN, "torque_gain", "a torque gain", above=0, upto=100.0,
        doc="the gain of force and compliant control on an angle output")]
    damping: Annotated[float, Q(
        u.DIMENSIONLESS, "damping", "the damping", least=0, upto=1.0,
        doc="the damping of the weighted least squares")] = 1e-4


class Param(Node):
    """A parameter: a named constant of the task, ``param push_force = 25 N``.

    ``text`` is its value as written (a quantity, or an expression of earlier parameters:
    ``push_force + 5 N``); ``value_si`` the folded SI value and ``dims`` its dimension.
    """

    text: str
    # Its dimension is its own (``dims``): only finiteness is checked here.
    value_si: Annotated[float, Q(None, "value", "a parameter value")]
    dims: tuple[int, int, int, int] = (0, 0, 0, 0)


class Task(Node):
    """A whole task file. Keys mirror the file's top-level sections.

    ``params`` are declared in file order; every use of one is folded to its SI value in
    the field that uses it (which keeps the name in ``param_exprs``).
    """

    task: str
    version: int = 1
    description: str = ""
    params: dict[str, Param] = Field(default_factory=dict)
    _omit_if_empty: ClassVar[tuple[str, ...]] = ("param_exprs", "params")
    robot: RobotSpec
    scene: SceneSpec
    frames: dict[str, FrameSpec]
    chains: dict[str, Chain]
    outputs: dict[str, Output]
    defaults: Defaults
    initial: str
    final: dict[str, Literal["success", "failure"]]
    states: dict[str, State]
    estimators: dict[str, Estimator] = Field(default_factory=dict)
    elements: dict[str, Element] = Field(default_factory=dict)
    tree: TaskTree | None = None
    # Where each key path is written, as the loader read it (dsl.source_map): no part of
    # the task (not in its JSON, so not in its equality), kept for the errors found later.
    _source: SourceMap | None = PrivateAttr(default=None)

    @property
    def source_map(self) -> SourceMap | None:
        """The source map of the text this task was loaded from (None: built in code)."""
        return self._source

    def with_source_map(self, source: SourceMap) -> Task:
        """This task, keeping ``source`` as its :attr:`source_map`."""
        self._source = source  # a private attribute: settable though the model is frozen
        return self

    def to_json_dict(self) -> dict[str, Any]:
        """The model as plain JSON data, without source positions (the golden format).

        Optional sections left empty are left out, as a file that does not write them."""
        empty = {k for k in ("estimators", "elements") if not getattr(self, k)}
        if self.tree is None:
            empty.add("tree")
        return self.model_dump(mode="json", exclude=empty or None)


# Imported last: dsl.elements builds on the states above (it expands them into plain states).
from dsl.elements import Element  # noqa: E402

Task.model_rebuild()

# The names of this module. Besides its own classes: the section types docs/api.md names
# at dsl.model (what snapfit.api's ur5e, limits, ft_sensor, scene, uniform, translate,
# rotate_zyx and fixed return). They are defined in dsl.robot_spec, dsl.scene_spec and
# dsl.chains; the code of this repository imports them from there.
__all__ = [
    "Defaults", "Distribution", "ElementRun", "Fixed", "Limits", "Output", "Param",
    "RobotSpec", "RotateZYX", "SceneSpec", "SensorSpec", "State", "Store", "Task",
    "Timeout", "Transition", "Translate",
]
