"""``.task`` files -> :class:`dsl.model.Task`: the operator's syntax, the same model.

The text is parsed by :mod:`dsl.text.parser` (grammar ``dsl/task.lark``); each top-level
statement is then read by one function of the table ``_SECTIONS`` below, into the fields
of the model. States live in :mod:`dsl.text.states`, frames and chains in
:mod:`dsl.text.chains`, the reading machinery in :mod:`dsl.text.reader`. Key paths and the
model are the YAML front end's, so ``dsl.checks`` runs unchanged and
``load_text(yaml) == load_text(task)`` for one task.

A model node's ``pos`` is where its statement (or, for a link's transform, its keyword)
starts; a transition and a timeout sit at their target state's name, as in YAML.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from lark import Token, Tree

from dsl import model as m
from dsl.errors import Diagnostic, SourcePos, TaskFileError
from dsl.expression_tree import Expr, Name
from dsl.fields import keyed, q_of, required
from dsl.params import ParamError, ParamTable
from dsl.presets import preset_fillable, preset_problem
from dsl.robot_spec import Limits, RobotSpec
from dsl.scene_spec import Distribution, SceneSpec, SensorSpec
from dsl.text.chains import read_chain, read_frame
from dsl.text.elements import read_element
from dsl.text.estimators import read_estimator
from dsl.text.parser import parse_tree
from dsl.text.reader import Builder, Skip, TaskSource, keyed_line, require, subtrees, tokens
from dsl.text.states import order_constraints, read_state
from dsl.text.trees import read_tree
from dsl.units import UnitError, dims_words

Fields = dict[str, Any]

# --- robot ---------------------------------------------------------------------------------


def _robot(b: Builder, tree: Tree[Token]) -> RobotSpec:
    fields: Fields = {}
    head = tree.children[0]
    if isinstance(head, Token):
        fields["model"] = b.text_of(head)
        b.mark_value("robot.model", head)
    seen: dict[str, Any] = {}
    failed = False
    quantities = keyed(RobotSpec)
    for item in subtrees(tree):
        word = str(item.data)
        path = f"robot.{word}"
        try:
            b.once(seen, word, item, f"'{word}'", path)
            b.mark(path, item)
            args = item.children
            if word in ("mjcf", "interface", "flange", "ft_sensor"):
                fields[word] = b.text_of(args[0])
                b.mark_value(path, args[0])
                why = preset_problem("RobotSpec", fields[word]) if word == "interface" else None
                if why is not None:
                    raise b.fail(args[0], why, path)
            elif word == "joints":
                fields["joints"] = tuple(str(t) for t in tokens(item))
                for i, t in enumerate(tokens(item)):
                    b.mark_value(f"{path}[{i}]", t)
            elif word in quantities:
                field, q = quantities[word]
                fields[field] = b.field_value(args[0], path, q)
            elif word == "home":
                fields["home_q_rad"] = tuple(
                    b.field_value(q, f"{path}[{i}]", q_of(RobotSpec, "home_q_rad"))
                    for i, q in enumerate(args))
            else:
                fields["limits"] = keyed_line(b, item, "limit", Limits, "robot.limits",
                                          "the limits line")
        except Skip:
            failed = True
    supplied = preset_fillable("RobotSpec", fields)  # what a named interface preset gives
    need = [k for k, (f, _) in quantities.items()
            if required(RobotSpec, f) and f not in supplied]
    require(b, seen, ["flange", *need, "limits"], tree, "robot",
             "the robot block")
    if failed:
        raise Skip("robot")
    return b.build(RobotSpec, fields, tree, "robot")


Item = Tree[Token] | Token

# --- scene ---------------------------------------------------------------------------------

def _param(b: Builder, tree: Tree[Token]) -> tuple[str, int | float | str]:
    name, value = tree.children
    if isinstance(value, Tree):  # a signed number
        text = "".join(str(c) for c in value.children if c is not None)
        return str(name), int(text) if text.lstrip("-").isdigit() else float(text)
    return str(name), b.text_of(value)


_DISTRIBUTIONS = {"uniform": 2, "normal": 2, "fixed": 1}


def _uncertain(b: Builder, tree: Tree[Token], path: str) -> Distribution:
    kind_tok, *qtrees = tree.children[2:]
    assert isinstance(kind_tok, Token)
    kind = b.choice(kind_tok, list(_DISTRIBUTIONS), "distribution", path)
    params = q_of(Distribution, "params_si")
    qs = [b.quantity(q, f"{path}[{i}]") for i, q in enumerate(qtrees)]
    for i, q in enumerate(qtrees):
        b.field_value(q, f"{path}[{i}]", params)
    want = _DISTRIBUTIONS[kind]
    if len(qs) != want:
        shape = {"uniform": "(low, high)", "normal": "(mean, std)", "fixed": "(value)"}[kind]
        raise b.fail(kind_tok, f"{kind} takes {want} quantit{'ies' if want > 1 else 'y'} "
                     f"{shape}, got {len(qs)}", path)
    if len({q.dims for q in qs}) > 1:
        raise b.fail(kind_tok, f"the two values of {kind} must have one dimension; got "
                     f"{dims_words(qs[0].dims)} and {dims_words(qs[1].dims)}", path)
    return b.build(Distribution, {"kind": kind, "params_si": tuple(q.value_si for q in qs),
                                  "dims": qs[0].dims}, tree, path)


def _scene(b: Builder, tree: Tree[Token]) -> SceneSpec:
    head = tree.children[0]
    assert isinstance(head, Token)
    params: dict[str, int | float | str] = {}
    uncertainties: dict[str, Distribution] = {}
    fields: Fields = {"name": b.text_of(head), "params": params,
                      "uncertainties": uncertainties}
    b.mark_value("scene.name", head)
    seen: dict[str, Any] = {}
    failed = False
    for item in subtrees(tree):
        try:
            if item.data == "param":
                name, value = _param(b, item)
                path = f"scene.params.{name}"
                b.once(seen, path, item, f"scene parameter '{name}'", path)
                b.mark(path, item, anchor=False)
                params[name] = value
            elif item.data == "uncertain":
                name = str(item.children[1])
                path = f"scene.uncertainties.{name}"
                b.once(seen, path, item, f"uncertainty '{name}'", path)
                b.mark(path, item)
                uncertainties[name] = _uncertain(b, item, path)
            else:
                b.once(seen, "sensor", item, "the 'sensor' line", "scene.sensor")
                b.mark("scene.sensor", item)
                fields["sensor"] = keyed_line(b, item, "sensor_item", SensorSpec,
                                          "scene.sensor", "the sensor line")
        except Skip:
            failed = True
    require(b, seen, ["sensor"], tree, "scene", "the scene block")
    if failed:
        raise Skip("scene")
    return b.build(SceneSpec, fields, tree, "scene")


# --- outputs -------------------------------------------------------------------------------

def _output(b: Builder, tree: Tree[Token], outputs: dict[str, m.Output]) -> None:
    pairs: list[tuple[Token, Expr]]
    if tree.data == "outputs":
        pairs = [(t, Name(id=str(t), pos=b.pos(t))) for t in tokens(tree)]
    else:
        name, expr = tree.children
        assert isinstance(name, Token)
        pairs = [(name, b.expr(expr, f"outputs.{name}"))]
    for tok, expr_node in pairs:
        path = f"outputs.{tok}"
        if str(tok) in outputs:
            raise b.fail(tok, f"output '{tok}' is declared twice", path)
        b.mark(path, tok)
        outputs[str(tok)] = b.build(m.Output, {"expr": expr_node}, tok, path)
        b.table.output_signals(str(tok))  # a setpoint may read it (dsl.params.setpoint)


# --- gains, start and end ---------------------------------------------------------------------

def _defaults(b: Builder, tree: Tree[Token]) -> m.Defaults:
    defaults: m.Defaults = keyed_line(b, tree, "default", m.Defaults, "defaults",
                                  "the defaults line")
    return defaults


def _final(b: Builder, tree: Tree[Token], final: dict[str, str]) -> None:
    for item in subtrees(tree, "final_item"):
        name, kind = item.children
        assert isinstance(name, Token) and isinstance(kind, Token)
        path = f"final.{name}"
        if str(name) in final:
            raise b.fail(name, f"final state '{name}' is given twice", path)
        b.mark(path, name, anchor=False)
        if str(kind) not in ("success", "failure"):
            raise b.fail(kind, f"final state '{name}' is 'success' or 'failure', got '{kind}'",
                         path)
        final[str(name)] = str(kind)


# --- the task ---------------------------------------------------------------------------------

class _Task:
    """The fields of the Task, filled statement by statement."""

    def __init__(self, b: Builder) -> None:
        self.b = b
        self.fields: Fields = {"params": {}, "frames": {}, "chains": {}, "outputs": {},
                               "final": {}, "states": {}}
        self.seen: dict[str, Any] = {}

    def one(self, key: str, tree: Tree[Token], what: str,
            read: Callable[[Builder, Tree[Token]], Any], field: str) -> None:
        self.b.once(self.seen, key, tree, what, key)
        self.b.mark(key, tree)
        self.fields[field] = read(self.b, tree)

    def named(self, section: str, tree: Tree[Token], what: str,
              read: Callable[[Builder, Tree[Token], str], Any]) -> None:
        name = str(tree.children[0])
        path = f"{section}.{name}"
        if name in self.fields[section]:
            first = self.b.out.source.values.get(path)
            where = f" (first at line {first.line})" if first is not None else ""
            raise self.b.fail(tree.children[0], f"{what} '{name}' is defined twice{where}",
                              path)
        self.seen.setdefault(section, tree)
        self.b.mark(path, tree)
        self.fields[section][name] = read(self.b, tree, path)

    def task_line(self, tree: Tree[Token]) -> None:
        name, version, description = tree.children
        assert name is not None
        self.b.once(self.seen, "task", tree, "the 'task' line", "task")
        self.b.mark("task", tree)
        self.fields["task"] = self.b.text_of(name)
        if version is not None:
            self.fields["version"] = int(str(version)[1:])
        if description is not None:
            self.fields["description"] = self.b.text_of(description)

    def param(self, tree: Tree[Token]) -> None:
        name, qty = tree.children
        assert isinstance(name, Token) and isinstance(qty, Tree)
        path = f"params.{name}"
        b = self.b
        b.mark(path, tree)
        written = b.text[qty.meta.start_pos:qty.meta.end_pos]
        try:
            self.fields["params"][str(name)] = b.table.declare(str(name), written, b.pos(qty),
                                                                      b.pos(name))
        except UnitError as e:
            at = b.pos(qty)
            raise b.fail(SourcePos(at.file, at.line, at.col + e.offset), e.message, path,
                         e.hint) from e
        except ParamError:  # a bad --param override: the run's, not the file's
            raise
        except TaskFileError as e:
            raise b.absorb(e, path) from e

    def section(self, tree: Tree[Token]) -> None:
        kind = str(tree.data)
        if kind == "param_line":
            self.param(tree)
        elif kind == "task_line":
            self.task_line(tree)
        elif kind == "robot":
            self.one("robot", tree, "the robot block", _robot, "robot")
        elif kind == "scene":
            self.one("scene", tree, "the scene block", _scene, "scene")
        elif kind == "frame":
            self.named("frames", tree, "frame", read_frame)
        elif kind == "chain":
            self.named("chains", tree, "chain", read_chain)
        elif kind in ("outputs", "output"):
            self.seen.setdefault("outputs", tree)
            _output(self.b, tree, self.fields["outputs"])
        elif kind == "defaults":
            self.one("defaults", tree, "the 'defaults' line", _defaults, "defaults")
        elif kind == "initial":
            self.b.once(self.seen, "initial", tree, "the 'start' line", "initial")
            self.b.mark("initial", tree)
            self.b.mark_value("initial", tree.children[0])  # an unknown state: at its name
            self.fields["initial"] = str(tree.children[0])
        elif kind == "final":
            self.seen.setdefault("final", tree)
            self.b.mark("final", tree)
            _final(self.b, tree, self.fields["final"])
        elif kind == "estimator":
            self.fields.setdefault("estimators", {})
            self.named("estimators", tree, "estimator", read_estimator)
        elif kind == "element":
            self.fields.setdefault("elements", {})
            self.named("elements", tree, "element", read_element)
        elif kind == "tree":
            self.one("tree", tree, "the tree block", read_tree, "tree")
        else:
            self.named("states", tree, "state", read_state)


# The statements a task must have, with how each is written.
_REQUIRED = {
    "task": "'task NAME'", "robot": "a 'robot' block", "scene": "a 'scene' block",
    "frames": "'frame' lines", "chains": "a 'chain' block", "outputs": "an 'outputs' line",
    "defaults": "a 'defaults' line", "initial": "a 'start STATE' line",
    "final": "a 'final' line", "states": "'state' blocks",
}


def parse_task(text: str, filename: str, table: ParamTable | None = None
               ) -> tuple[m.Task, TaskSource]:
    """Build the Task of ``.task`` text. Raises TaskFileError with every problem found.

    ``table`` may carry parameter overrides for this run (``dsl.params``).

    Returns what the front end learnt of the text too: its source map and kept quantities
    feed the static checks, its anchors and spellings the formatter.
    """
    tree = parse_tree(text, filename)
    b = Builder(text, filename, table)
    sections = subtrees(tree)
    if not sections:
        raise TaskFileError([Diagnostic("the file is empty; a task file starts with "
                                        "'task NAME'", SourcePos(filename, 1, 1))])
    t = _Task(b)
    # Where each parameter is declared: a use above its declaration is told where it is.
    b.table.declared_below = {str(item.children[0]): b.pos(item.children[0])
                              for item in sections if str(item.data) == "param_line"}
    failed = False
    for item in sections:
        try:
            t.section(item)
        except Skip:
            failed = True
    first = b.pos(sections[0])
    for key, how in _REQUIRED.items():
        if key not in t.seen and not (key == "task" and "task" in t.fields):
            b.fail(first, f"missing {key} in the task file: write {how}", key)
    if b.diags or failed:
        raise TaskFileError(b.diags)
    t.fields["states"] = order_constraints(t.fields["states"], list(t.fields["outputs"]))
    if "elements" in t.fields:
        t.fields["elements"] = order_constraints(t.fields["elements"],
                                                 list(t.fields["outputs"]))
    try:
        task: m.Task = b.build(m.Task, t.fields, first, "")
    except Skip:
        raise TaskFileError(b.diags) from None
    return task, b.out


__all__ = ["TaskSource", "parse_task"]
