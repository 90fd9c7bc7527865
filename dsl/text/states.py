"""The ``state`` blocks of ``.task`` files: constraints, transitions, timeouts, guards.

A constraint names its output and its mode in words (``move z to 16 mm``, ``move z at
-40 mm/s``, ``hold x y``, ``force z 3 N gain 1 mm/s/N``); the key paths of its quantities
are the YAML ones (``states.s.constraints.z.velocity``), so ``dsl.checks`` checks their
units against the output. Constraints are stored in the order of the task's outputs (see
:func:`order_constraints`), whatever order a state writes them in.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

from lark import Token, Tree

from dsl import model as m
from dsl.control_modes import CompliantMode, ForceMode, HoldMode, PositionMode, VelocityMode
from dsl.elements import Element
from dsl.fields import q_of
from dsl.stored import taken_when_read
from dsl.text.patterns import PATTERNS, read_pattern
from dsl.text.reader import Builder, Skip, subtrees, tokens

Block = TypeVar("Block", m.State, Element)  # what order_constraints sorts

# The constraint statements of a state block (and of an element block, dsl.text.elements).

CONSTRAINTS = ("move_to", "move_by", "move_at", "hold", "force", "compliant", *PATTERNS)


def _gain(b: Builder, tree: Any, path: str, position: bool) -> dict[str, float]:
    """The optional ``gain Q`` of a constraint, as the model field it fills."""
    if tree is None:
        return {}
    q = tree.children[0]
    if position:
        return {"gain_per_s": b.field_value(q, f"{path}.gain", q_of(PositionMode,
                                                                    "gain_per_s"))}
    return {"gain_si": b.keep(q, f"{path}.gain", q_of(ForceMode, "gain_si"))}


def _constraint(b: Builder, tree: Tree[Token], out: str, path: str) -> Any:
    kind = str(tree.data)
    args = tree.children
    if kind in PATTERNS:
        return read_pattern(b, tree, path)
    if kind in ("move_to", "move_by"):
        value, expr = b.setpoint(args[1], f"{path}.position",
                                 q_of(PositionMode, "setpoint_si"))
        fields = {"setpoint_si": value, "expr": expr,
                  "relative": kind == "move_by", **_gain(b, args[2], path, True)}
        return b.build(PositionMode, fields, tree, path)
    if kind == "move_at":
        velocity, expr = b.setpoint(args[1], f"{path}.velocity",
                                    q_of(VelocityMode, "velocity_si"))
        named: dict[str, Any] = {}
        if isinstance(args[2], Tree):  # profile "FILE": a learned approach model
            where = args[2].children[0]
            b.mark(f"{path}.profile", where, anchor=False)
            named = {"profile": b.text_of(where), "profile_pos": b.pos(where)}
        return b.build(VelocityMode, {"velocity_si": velocity, "expr": expr, **named},
                       tree, path)
    if kind == "hold":
        return b.build(HoldMode, _gain(b, args[-1], path, True), tree, path)
    if kind == "force":
        value, expr = b.setpoint(args[1], f"{path}.force", q_of(ForceMode, "setpoint_si"))
        fields = {"setpoint_si": value, "expr": expr, **_gain(b, args[2], path, False)}
        return b.build(ForceMode, fields, tree, path)
    fields = {"stiffness_si": b.keep(args[1], f"{path}.compliant.stiffness",
                                     q_of(CompliantMode, "stiffness_si")),
              **_gain(b, args[2], path, False)}
    return b.build(CompliantMode, fields, tree, path, {"stiffness_si": "compliant.stiffness"})


class StateFields:
    """The fields of one State (or Element: ``kind``), filled statement by statement."""

    def __init__(self, b: Builder, name: str, path: str, kind: str = "state") -> None:
        self.b, self.name, self.path, self.kind = b, name, path, kind
        self.constraints: dict[str, Any] = {}
        self.free: list[str] = []
        self.first: dict[str, Any] = {}
        self.transitions: list[m.Transition] = []
        self.fail_if: list[Any] = []
        self.stores: list[m.Store] = []
        self.fields: dict[str, Any] = {}
        self.seen: dict[str, Any] = {}

    def read_body(self, tree: Tree[Token], other: Callable[[Tree[Token]], None]) -> bool:
        """A block's description and statements (a state's or an element's): constraints
        are read here, every other statement by ``other``. True if any statement failed
        (its error is recorded; the others are still read, so one pass reports them all)."""
        description = tree.children[1]
        if description is not None:
            self.fields["description"] = self.b.text_of(description)
        failed = False
        for item in subtrees(tree):
            try:
                if item.data in CONSTRAINTS:
                    self.constraint(item)
                else:
                    other(item)
            except Skip:
                failed = True
        return failed

    def constraint(self, tree: Tree[Token]) -> None:
        outs = [t for t in tokens(tree) if t.type == "NAME"]
        outs = outs if tree.data == "hold" else outs[:1]
        if tree.data == "spiral":  # the partner output is the spiral's too
            partner = [t for t in tokens(tree) if t.type == "NAME"][1]
            self._claim(partner, f"{self.path}.constraints.{outs[0]}.spiral")
        for tok in outs:
            out = str(tok)
            path = f"{self.path}.constraints.{out}"
            self._claim(tok, path)
            self.b.mark(path, tok)
            self.constraints[out] = _constraint(self.b, tree, out, path)

    def free_line(self, tree: Tree[Token]) -> None:
        """A ``free OUT...`` line: each output given no constraint elsewhere in the block."""
        self.b.mark(f"{self.path}.free", tree)
        for tok in tokens(tree):
            at = f"{self.path}.free[{len(self.free)}]"  # as YAML records a list's entries
            self.b.mark_value(at, tok)
            self._claim(tok, at, free=True)
            self.free.append(str(tok))

    def _claim(self, tok: Token, path: str, free: bool = False) -> None:
        out = str(tok)
        if out in self.first:
            first, was_free = self.first[out]
            line = self.b.pos(first).line
            if free and was_free:
                raise self.b.fail(tok, f"'{out}' is named free twice in {self.kind} "
                                  f"'{self.name}' (first at line {line})", path)
            if free or was_free:
                raise self.b.fail(tok, f"'{out}' is both free and constrained in {self.kind} "
                                  f"'{self.name}' (first at line {line}); 'free' names the "
                                  f"outputs the {self.kind} gives no constraint", path)
            raise self.b.fail(tok, f"'{out}' is constrained twice in {self.kind} "
                              f"'{self.name}' (first at line {line}); give each output one "
                              "constraint", path)
        self.first[out] = (tok, free)

    def exit(self, tree: Tree[Token]) -> None:
        kind = str(tree.data)
        b = self.b
        if kind == "until":
            i = len(self.transitions)
            path = f"{self.path}.until[{i}]"
            b.mark(path, tree)
            cond_tree, target = tree.children
            assert isinstance(target, Token)
            cond = b.expr(cond_tree, path)
            self.transitions.append(m.Transition(condition=cond, target=str(target),
                                                 pos=b.pos(target)))
        elif kind == "fail_if":
            path = f"{self.path}.fail_if[{len(self.fail_if)}]"
            b.mark(path, tree)
            self.b.out.source.values.setdefault(f"{self.path}.fail_if", b.pos(tree))
            self.fail_if.append(b.expr(tree.children[0], path))
        elif kind == "timeout":
            path = f"{self.path}.timeout"
            b.once(self.seen, kind, tree, f"the timeout of state '{self.name}'", path)
            b.mark(path, tree)
            qty, target = tree.children
            assert isinstance(target, Token)
            after = b.field_value(qty, path, q_of(m.Timeout, "after_s"))
            self.fields["timeout"] = b.build(m.Timeout, {"after_s": after, "target": str(target)},
                                             target, path)
        elif kind == "store":
            path = f"{self.path}.store[{len(self.stores)}]"
            b.mark(path, tree)
            name, expr_tree, when = tree.children
            assert isinstance(name, Token)
            why = taken_when_read(str(name), b.table)
            if why is not None:
                raise b.fail(name, why, path)
            expr = b.expr(expr_tree, path)
            b.table.signals.add(str(name))  # later setpoints may read it
            self.stores.append(m.Store(name=str(name), expr=expr,
                                       when="exit" if when is not None else "entry",
                                       pos=b.pos(name)))
        else:
            path = f"{self.path}.on_failure"
            b.once(self.seen, kind, tree, f"the on_failure of state '{self.name}'", path)
            b.mark(path, tree)
            self.fields["on_failure"] = str(tree.children[0])


def read_state(b: Builder, tree: Tree[Token], path: str) -> m.State:
    """One ``state NAME "description":`` block."""
    name = str(tree.children[0])
    s = StateFields(b, name, path)

    def statement(item: Tree[Token]) -> None:
        if item.data == "run":
            b.once(s.seen, "run", item, f"the run of state '{name}'", f"{path}.run")
            s.fields["run"] = run_of(b, item, path)
        elif item.data == "free":
            s.free_line(item)
        else:
            s.exit(item)

    failed = s.read_body(tree, statement)
    if failed:
        raise Skip(path)
    fields = {**s.fields, "constraints": s.constraints, "transitions": tuple(s.transitions),
              "fail_if": tuple(s.fail_if), "stores": tuple(s.stores), "free": tuple(s.free)}
    return b.build(m.State, fields, tree, path, {"transitions": "until"})


def run_of(b: Builder, tree: Tree[Token], path: str) -> m.ElementRun:
    """``run ELEMENT -> TARGET`` in a state (a task element, ``dsl.elements``)."""
    element, target = tree.children
    assert isinstance(element, Token) and isinstance(target, Token)
    b.mark(f"{path}.run", tree)
    b.mark(f"{path}.run.element", element, anchor=False)
    run: m.ElementRun = b.build(m.ElementRun, {"element": str(element), "target": str(target)},
                                target, f"{path}.run")
    return run


def order_constraints(blocks: dict[str, Block], outputs: list[str]) -> dict[str, Block]:
    """The states (or elements) with their constraints in output order (unknown outputs
    last, as written).

    The order of a mapping is not part of its meaning, but it is part of ``to_json``: this
    makes the JSON of a ``.task`` file equal to that of a YAML file that lists constraints
    by output, as the shipped tasks do.
    """
    rank = {name: i for i, name in enumerate(outputs)}
    out = {}
    for name, block in blocks.items():
        keys = sorted(block.constraints, key=lambda k: rank.get(k, len(rank)))
        constraints = {k: block.constraints[k] for k in keys}
        out[name] = block.model_copy(update={"constraints": constraints})
    return out
