"""The task builder: a task written as Python calls, built into a checked ``dsl.model.Task``.

::

    t = TaskBuilder("estop_button", "Insert the switch.", robot=..., scene=..., gains=...)
    t.frame("slot", scene="slot")
    switch = t.chain("switch", o1="slot", f1="above_slot", f2="switch_tip", o2="flange")
    switch.o1_f1(translate(x="x", y="y", z="z"))
    ...
    task = t.build()

``build()`` runs the same checks as loading a task file and raises one
:class:`~dsl.errors.TaskFileError` with every error, each at the user's line that caused it.
"""

from __future__ import annotations

import dataclasses
import re
import warnings
from collections.abc import Collection
from typing import Any, Literal, TypeVar

from dsl import model as m
from dsl.builder.caller import caller_pos, source_line
from dsl.builder.element import ElementBuilder
from dsl.builder.parts import make
from dsl.builder.quantities import Quantity, as_quantity, parameter
from dsl.builder.record import Record
from dsl.builder.signal_objects import Signal
from dsl.builder.state import FinalState, StateBuilder, Target, target_name
from dsl.chains import Chain, Fixed, FrameSpec, RotateZYX, Transform, Translate
from dsl.checks import check_task, setpoint_units
from dsl.elements import expand
from dsl.errors import Diagnostic, SourcePos, TaskFileError, TaskWarning
from dsl.estimators import Estimator
from dsl.expression_tree import Name
from dsl.params import check_params
from dsl.robot_spec import RobotSpec
from dsl.scene_spec import SceneSpec
from dsl.trees import TaskTree
from dsl.units import ANGLE, LENGTH, Dims

V = TypeVar("V")
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")

LINKS = ("o1_f1", "f1_f2", "f2_o2")


class ChainBuilder:
    """A kinematic chain ``o1 -> f1 -> f2 -> o2``; give each of its three links once."""

    def __init__(self, name: str, frames: tuple[str, str, str, str], record: Record,
                 pos: SourcePos | None) -> None:
        self.name = name
        self.frames = frames
        self.pos = pos
        self._record = record
        self._links: dict[str, tuple[Transform, ...]] = {}

    def _link(self, link: str, transforms: tuple[Transform, ...]) -> ChainBuilder:
        pos = caller_pos()
        path = f"chains.{self.name}.{link}"
        bad = [t for t in transforms if not isinstance(t, Translate | RotateZYX | Fixed)]
        if bad:
            raise TypeError(f"a link is made of translate(), rotate_zyx() and fixed(); got "
                            f"{bad[0]!r}")
        if link in self._links:
            self._record.problem(f"link {link} of chain '{self.name}' is given twice", pos, path)
            return self
        self._links[link] = transforms
        self._record.at(path, pos)
        return self

    def o1_f1(self, *transforms: Transform) -> ChainBuilder:
        """The link from the object frame o1 to the feature frame f1."""
        return self._link("o1_f1", transforms)

    def f1_f2(self, *transforms: Transform) -> ChainBuilder:
        """The link between the two feature frames."""
        return self._link("f1_f2", transforms)

    def f2_o2(self, *transforms: Transform) -> ChainBuilder:
        """The link from the feature frame f2 to the object frame o2."""
        return self._link("f2_o2", transforms)

    def coord_dims(self) -> dict[str, Dims]:
        """The dimension of every coordinate declared so far (length or angle)."""
        dims: dict[str, Dims] = {}
        for t in (t for link in self._links.values() for t in link):
            if isinstance(t, Translate):
                dims.update((a.coord, LENGTH) for a in t.axes)
            elif isinstance(t, RotateZYX):
                dims.update((c, ANGLE) for c in t.coords)
        return dims

    def build(self) -> Chain:
        for link in LINKS:
            if link not in self._links:
                self._record.problem(f"chain '{self.name}' has no {link} link: call "
                                     f".{link}(...) on it", self.pos, f"chains.{self.name}")
        o1, f1, f2, o2 = self.frames
        links: dict[str, Any] = {link: self._links.get(link, ()) for link in LINKS}
        return Chain(o1=o1, f1=f1, f2=f2, o2=o2, pos=self.pos, **links)


# Each section TaskBuilder takes whole: its type, and the call that makes one.
_SECTIONS: tuple[tuple[str, type, str], ...] = (
    ("robot", RobotSpec, "ur5e(limits=limits(...), ...), or a loaded task's .robot"),
    ("scene", SceneSpec, "estop_box(sensor=ft_sensor(...), ...) or scene(NAME, ...), or a "
                         "loaded task's .scene"),
    ("gains", m.Defaults, "gains(position_gain=..., ...), or a loaded task's .defaults"),
)


def _shown(value: object) -> str:
    """``the str 'ur5e'``: a wrong argument as the message names it."""
    text = repr(value)
    return f"the {type(value).__name__} {text if len(text) <= 40 else text[:37] + '...'}"


def _check_arguments(name: object, description: object, robot: object, scene: object,
                     gains: object) -> None:
    """TypeError naming the first argument of TaskBuilder that is of the wrong kind (a
    section given as its name: ``robot="ur5e"``), and what makes a right one."""
    if not isinstance(name, str):
        raise TypeError(f"TaskBuilder: the task's name is a text such as 'estop_button', "
                        f"got {_shown(name)}")
    if not isinstance(description, str):
        raise TypeError(f"TaskBuilder: description is a text, got {_shown(description)}")
    given = {"robot": robot, "scene": scene, "gains": gains}
    for key, kind, maker in _SECTIONS:
        if not isinstance(given[key], kind):
            raise TypeError(f"TaskBuilder: {key}= is the task's {key} section, made with "
                            f"{maker}; got {_shown(given[key])}")


class TaskBuilder:
    """A task built in code. ``build()`` returns the frozen, checked ``dsl.model.Task``.

    ``robot`` (``ur5e(...)``), ``scene`` (``estop_box(...)``) and ``gains`` (``gains(...)``)
    are the model's robot, scene and defaults sections, given whole.
    """

    def __init__(self, name: str, description: str = "", *, robot: RobotSpec,
                 scene: SceneSpec, gains: m.Defaults) -> None:
        self.pos = caller_pos()
        _check_arguments(name, description, robot, scene, gains)
        self.name = name
        self.description = description
        self.warnings: list[Diagnostic] = []
        self._record = Record()
        self._robot, self._scene, self._gains = robot, scene, gains
        for key, node in (("robot", robot), ("scene", scene), ("defaults", gains)):
            self._record.at(key, node.pos)
        self._params: dict[str, m.Param] = {}
        self._frames: dict[str, FrameSpec] = {}
        self._chains: dict[str, ChainBuilder] = {}
        self._outputs: dict[str, m.Output] = {}
        self._final: dict[str, FinalState] = {}
        self._kinds: dict[str, Literal["success", "failure"]] = {}
        self._states: dict[str, StateBuilder] = {}
        self._initial: str | None = None
        self._estimators: dict[str, Estimator] = {}
        self._elements: dict[str, ElementBuilder] = {}
        self._tree: TaskTree | None = None

    def __repr__(self) -> str:
        return f"TaskBuilder({self.name!r})"

    def _unique(self, kind: str, name: str, taken: Collection[str], pos: SourcePos | None,
                path: str) -> bool:
        if name in taken:
            self._record.problem(f"{kind} '{name}' is defined twice", pos, path)
            return False
        self._record.at(path, pos)
        return True

    def _add(self, kind: str, table: dict[str, V], name: str, value: V,
             pos: SourcePos | None, section: str) -> V:
        """``value`` entered in ``table`` as ``name`` (a "defined twice" problem if the name
        is taken there); returned either way, so the caller's builder still works."""
        if self._unique(kind, name, table, pos, f"{section}.{name}"):
            table[name] = value
        return value

    # --- parameters ----------------------------------------------------------------------

    def param(self, name: str, value: Quantity) -> Quantity:
        """A parameter: a named constant, ``t.param("push_force", 25 * N)``.

        Returns a quantity usable wherever one is (setpoints, gains, limits, thresholds,
        timeouts), arithmetic included (``push + 5 * N``); the task keeps the name where it
        is used, so ``save()`` writes ``force z push_force``, not the number.
        """
        pos = caller_pos()
        if not _NAME.match(name):
            raise TypeError(f"a parameter name is a word (letters, digits, '_'), got {name!r}")
        q = as_quantity(value, f"parameter '{name}'")
        if self._unique("parameter", name, self._params, pos, f"params.{name}"):
            self._params[name] = m.Param(text=str(q), value_si=float(q.value_si), dims=q.dims,
                                         pos=pos)
        return parameter(name, q)

    # --- frames, chains, outputs ---------------------------------------------------------

    def frame(self, name: str, *, scene: str | None = None, robot: str | None = None) -> str:
        """An object frame from the scene (its NOMINAL pose) or a site of the robot model.

        Give exactly one of ``scene=`` or ``robot=``: the frame's name there. Returns ``name``.
        """
        pos = caller_pos()
        if (scene is None) == (robot is None):
            raise TypeError(f"frame '{name}' comes from the scene or the robot: give exactly "
                            "one of scene='...' or robot='...'")
        source, ref = ("scene", scene) if scene is not None else ("robot", robot)
        if self._unique("frame", name, self._frames, pos, f"frames.{name}"):
            self._frames[name] = make(FrameSpec, f"frame '{name}'", source=source, ref=ref)
        return name

    def chain(self, name: str, *, o1: str, f1: str, f2: str, o2: str) -> ChainBuilder:
        """A chain ``o1 -> f1 -> f2 -> o2`` between object frames o1 and o2 through the new
        feature frames f1 and f2; give its links on the returned builder."""
        pos = caller_pos()
        chain = ChainBuilder(name, (o1, f1, f2, o2), self._record, pos)
        return self._add("chain", self._chains, name, chain, pos, "chains")

    def _coord_dims(self) -> dict[str, Dims]:
        dims: dict[str, Dims] = {}
        for chain in self._chains.values():
            dims.update(chain.coord_dims())
        return dims

    def output(self, name: str, expr: Signal | None = None) -> Signal:
        """A controlled output: a feature coordinate (``expr`` None: the coordinate ``name``)
        or an expression of one chain's coordinates. Returns its signal for conditions."""
        pos = caller_pos()
        if not isinstance(expr, Signal | None):
            raise TypeError(f"output '{name}' is a coordinate expression such as "
                            f"signal('z') - signal('z0'); got {expr!r}")
        node = Name(id=name, pos=pos) if expr is None else expr.node
        if self._unique("output", name, self._outputs, pos, f"outputs.{name}"):
            self._outputs[name] = m.Output(expr=node, pos=pos)
        dims = self._coord_dims().get(name) if expr is None else expr.dims
        return Signal(Name(id=name, pos=pos), dims)

    def outputs(self, *names: str) -> tuple[Signal, ...]:
        """Feature coordinates as outputs, in this order; returns their signals."""
        return tuple(self.output(n) for n in names)

    # --- the state machine ---------------------------------------------------------------

    def _final_state(self, name: str, kind: Literal["success", "failure"]) -> FinalState:
        pos = caller_pos()
        if self._unique("final state", name, self._final, pos, f"final.{name}"):
            self._final[name] = FinalState(name)
            self._kinds[name] = kind
        return self._final[name]

    def success(self, name: str) -> FinalState:
        """A final state that ends the run in success."""
        return self._final_state(name, "success")

    def failure(self, name: str) -> FinalState:
        """A final state that ends the run in failure."""
        return self._final_state(name, "failure")

    def state(self, name: str, description: str = "") -> StateBuilder:
        """A new state; give its constraints and exits on the returned builder."""
        pos = caller_pos()
        builder = StateBuilder(name, description, self._record, pos)
        return self._add("state", self._states, name, builder, pos, "states")

    def initial(self, state: Target) -> None:
        """The state the run starts in."""
        pos = caller_pos()
        if self._initial is not None:
            self._record.problem("the initial state is given twice", pos, "initial")
        self._initial = target_name(state)
        self._record.at("initial", pos)

    def element(self, name: str, description: str = "") -> ElementBuilder:
        """A task element (``dsl.elements``): give its constraints, ``step()`` and
        ``stop()`` on the returned builder; states run it with ``run(element, target)``."""
        pos = caller_pos()
        builder = ElementBuilder(name, description, self._record, pos)
        return self._add("element", self._elements, name, builder, pos, "elements")

    def tree(self, tree: TaskTree) -> None:
        """The task sequence tree (``dsl.trees``; ``TaskTree.from_design(json)`` reads the
        file ``assembly-run design -o OUT.json`` writes), entered by a transition to
        ``"tree"``."""
        pos = caller_pos()
        if self._tree is not None:
            self._record.problem("the tree is given twice", pos, "tree")
            return
        self._tree = tree
        self._record.at("tree", pos)

    def estimator(self, name: str, estimator: Estimator) -> None:
        """An estimator of an uncertainty coordinate (``kalman(...)``), named ``name``."""
        if self._unique("estimator", name, self._estimators, caller_pos(), f"estimators.{name}"):
            self._estimators[name] = estimator

    # --- the model -----------------------------------------------------------------------

    def _model(self) -> m.Task:
        if self._initial is None:
            self._record.problem("no initial state: call initial(state) on the task builder",
                                 self.pos, "initial")
        order = list(self._outputs)
        return m.Task(
            task=self.name, description=self.description, params=dict(self._params),
            robot=self._robot, scene=self._scene, defaults=self._gains,
            frames=dict(self._frames),
            chains={n: c.build() for n, c in self._chains.items()},
            outputs=dict(self._outputs),
            initial=self._initial or next(iter(self._states), ""),
            final=dict(self._kinds),
            states={n: s.build(order) for n, s in self._states.items()},
            estimators=dict(self._estimators),
            elements={n: e.element(order) for n, e in self._elements.items()},
            tree=self._tree,
            pos=self.pos,
        )

    def build(self) -> m.Task:
        """The checked task. Raises TaskFileError with every error; keeps ``warnings`` and
        shows each as a :class:`~dsl.errors.TaskWarning` (Python's ``warnings``).

        Runs the checks of ``dsl.load`` (names, 6-DOF accounting, units of conditions and of
        setpoints against their outputs, the state machine); every diagnostic is placed at
        the line of the call that made the part at fault.
        """
        at_calls = len(self._record.problems)
        # May add problems found only now (a missing link); states that run an element are
        # written out as the loaders write them (dsl.elements.expand).
        task = expand(self._model())
        checks = setpoint_units(task, self._record.quantities) + check_task(task) + \
            check_params(task)
        if self._initial is None:  # "no initial state" is said: not its knock-on as well
            checks = [d for d in checks if d.key_path != "initial"]
        found = list(self._record.problems) + checks
        del self._record.problems[at_calls:]  # so that build() may be called again
        placed = _placed(found, self._record)
        errors = [d for d in placed if d.severity == "error"]
        self.warnings = [d for d in placed if d.severity != "error"]
        if errors:
            raise TaskFileError(errors)
        try:
            self._check_runnable(task)
        except TaskFileError as e:  # at the call at fault, as the text's own problems
            raise TaskFileError(_placed(e.diagnostics, self._record)) from None
        for w in self.warnings:  # shown, not only kept: nobody reads t.warnings unasked
            warnings.warn(w.render(), TaskWarning, stacklevel=2)
        return task


    def _check_runnable(self, task: m.Task) -> None:
        """Raise TaskFileError for what ``run`` refuses beyond the text: a scene parameter
        or uncertainty the scene does not have, an arm file that does not load, a model
        file the task names that is missing or unfit. That takes the simulator and the
        runtime, which dsl may not import: ``snapfit.api``'s TaskBuilder does it; this one
        checks the text alone."""


def _placed(diags: list[Diagnostic], record: Record) -> list[Diagnostic]:
    """Diagnostics with a position (the recorded call for their key path) and source line."""
    source = record.source_map()
    out = []
    for d in diags:
        pos = d.pos if d.pos is not None else source.find(d.key_path) if d.key_path else None
        out.append(dataclasses.replace(d, pos=pos, source_line=d.source_line or source_line(pos)))

    def key(d: Diagnostic) -> tuple[int, str, int, int]:
        return (0, d.pos.file, d.pos.line, d.pos.col) if d.pos is not None else (1, "", 0, 0)

    return sorted(out, key=key)
