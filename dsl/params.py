"""Parameters: named constants of a task file, folded to SI values when the file is read.

``param push_force = 25 N`` (``.task``) or ``params: {push_force: 25 N}`` (YAML) declares a
parameter; any quantity may then be written as an expression of parameters and quantities
(``push_force``, ``push_force + 5 N``, ``2 * search_speed``, ``-search_speed``), with
dimensions checked as conditions check them (``dsl.dimension_rules.arith_dims``). A parameter
may use the parameters declared before it, so there are no cycles.

The value is folded here, at load time: a model field holds the SI float the runtime reads,
given to the model as a :class:`dsl.fields.Sourced` float that the model records in the
node's ``param_exprs`` (the canonical text of the expression), so that the writers write the
names back. In a condition, the largest constant subtree that uses a parameter becomes one
:class:`~dsl.expression_tree.Num` whose ``source`` is that text. Both syntaxes read through
:class:`ParamTable`, so they fold the same text to the same value and the same text.

A run may override a parameter (``assembly-run run FILE --param push_force=30 N``): the
override replaces the declared text, and must keep its dimension.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

from pydantic import BaseModel

from dsl import model as m
from dsl.dimension_rules import TypeProblem, arith_dims
from dsl.errors import Diagnostic, SourcePos, TaskFileError
from dsl.expression_parser import parse_expression
from dsl.expression_tree import (
    BinOp,
    BoolOp,
    Call,
    Compare,
    Expr,
    Name,
    Neg,
    Not,
    Num,
    children,
    walk,
)
from dsl.fields import Sourced, q_of
from dsl.name_suggestions import closest, did_you_mean
from dsl.node import Node
from dsl.signal_typing import TIME_SIGNALS, signal_dims
from dsl.units import Dims, Quantity, UnitError, dims_words, format_quantity, parse_quantity

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
# Functions whose argument is an output's name, never a value: ``travel(z)``.
OUTPUT_FUNCTIONS = ("travel", "error")
_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


class ParamError(TaskFileError):
    """An override of a parameter for one run (``dsl.load(..., params=...)``: the CLI's
    ``--param NAME=VALUE``, a sweep manifest's key ``params``) that cannot replace the
    declared value. Its fields say what is wrong, so that each caller words where the
    override came from (``--param NAME=TEXT``, ``params.NAME``) without reading a message:

    ``name``, the parameter as given; ``given``, the value text as given, or None where the
    value was not read (the name is no parameter); ``reason``, what is wrong, in words that
    do not say where the override came from; ``example``, for a value that does not read,
    a quantity of the parameter's dimension (its declared value), else empty.

    Its diagnostic is the ``--param`` wording (:meth:`option_words`), as the CLI shows it.
    """

    def __init__(self, name: str, given: str | None, reason: str, example: str = "") -> None:
        self.name, self.given, self.reason, self.example = name, given, reason, example
        hint = (f"a --param value is a quantity, e.g. --param '{name}={example}'" if example
                else "")
        super().__init__([Diagnostic(self.option_words(), None, hint=hint)])

    def option_words(self) -> str:
        """The refusal as ``--param`` gave the override: ``--param NAME=TEXT: reason``
        (``NAME=...`` where the value was not read)."""
        shown = "..." if self.given is None else self.given
        return f"--param {self.name}={shown}: {self.reason}"

    def __reduce__(self) -> tuple[type[ParamError], tuple[str | None, ...]]:
        # Rebuilt from its fields (TaskFileError's own rebuilds from diagnostics, which
        # this __init__ does not take), so the error crosses a process pool whole.
        return (type(self), (self.name, self.given, self.reason, self.example))


class OverrideFormError(ParamError):
    """A ``--param`` text that is not ``NAME=VALUE`` (:func:`parse_overrides`): no
    parameter or value can be told from it, so ``name`` is the whole text as given and
    ``given`` None. Only the command line has such a text (a manifest keeps pairs)."""

    def __init__(self, text: str) -> None:
        super().__init__(text, None, "not NAME=VALUE")

    def option_words(self) -> str:
        return f"--param takes NAME=VALUE, e.g. --param push_force=30 N; got '{self.name}'"

    def __reduce__(self) -> tuple[type[OverrideFormError], tuple[str]]:
        return (type(self), (self.name,))


@dataclass
class ParamTable:
    """The parameters declared so far in one file.

    ``overrides``: parameter name -> value text given for this run, replacing the declared
    text (``dsl.load(..., params=...)``).
    """

    params: dict[str, m.Param] = field(default_factory=dict)
    overrides: Mapping[str, str] = field(default_factory=dict)
    # Parameters whose declaration was wrong: their uses are not reported again.
    failed: set[str] = field(default_factory=set)
    # Names a setpoint may read besides the time signals (stored values, dsl.stored).
    signals: set[str] = field(default_factory=set)
    # The signals of the outputs declared so far (an output, its force or moment): names a
    # store may not take (dsl.stored.taken).
    output_signal_names: set[str] = field(default_factory=set)
    # Every parameter a .task file declares, by name, at its declaration: a name used
    # before that line is told where it is (the file is read top down).
    declared_below: dict[str, SourcePos] = field(default_factory=dict)

    def declare(self, name: str, text: str, pos: SourcePos,
                name_pos: SourcePos | None = None) -> m.Param:
        """Read ``param NAME = text`` (``pos``: where the text starts; ``name_pos``: where
        the name is, the parameter's own position). Raises TaskFileError."""
        if name in self.params:
            first = self.params[name].pos
            where = f" (first at line {first.line})" if first is not None else ""
            raise TaskFileError([Diagnostic(f"parameter '{name}' is declared twice{where}",
                                            name_pos or pos, key_path=f"params.{name}")])
        try:
            q = self.value(text, pos, f"params.{name}")
        except (UnitError, TaskFileError):
            self.failed.add(name)  # its uses say nothing more: the error is at its line
            raise
        if name in self.overrides:
            given = self.overrides[name]
            try:
                new = parse_quantity(given)  # a plain quantity: the run's value
            except UnitError as e:
                raise ParamError(name, given, e.message,
                                 example=format_quantity(q.value_si, q.dims)) from e
            if new.dims != q.dims:
                raise ParamError(name, given, f"'{name}' is {dims_words(q.dims)}, got "
                                              f"{dims_words(new.dims)}")
            q, text = new, given
        shown = q.value_si.source if isinstance(q.value_si, Sourced) else " ".join(text.split())
        why = q_of(m.Param, "value_si").problem(float(q.value_si), shown)
        if why is not None:  # 1e400 N: no parameter is infinite
            self.failed.add(name)
            if name in self.overrides:
                raise ParamError(name, text, why)
            raise TaskFileError([Diagnostic(why, pos, key_path=f"params.{name}")])
        param = m.Param(text=shown, value_si=float(q.value_si), dims=q.dims,
                        pos=name_pos or pos)
        self.params[name] = param
        return param

    def check_overrides(self) -> None:
        """Every override names a declared parameter; raises ParamError."""
        for name in self.overrides:
            if name not in self.params:
                raise ParamError(name, None, self._unknown(name))

    def _unknown(self, name: str) -> str:
        if name in self.declared_below:
            return (f"parameter '{name}' is used before it is declared, at line "
                    f"{self.declared_below[name].line}: declare it above the first line "
                    f"that uses it (a .task file is read from the top)")
        if not self.params:
            return (f"unknown parameter '{name}'; the task declares no parameters "
                    f"(in .task: 'param {name} = ...'; in YAML: 'params: {{{name}: ...}}')")
        return (f"unknown parameter '{name}'{did_you_mean(name, list(self.params))}; "
                f"parameters are {', '.join(self.params)}")

    # --- values -------------------------------------------------------------------------

    def value(self, text: str, pos: SourcePos, path: str) -> Quantity:
        """A quantity as written: a plain quantity (``-3 mm``), or an expression of
        parameters, folded (its ``value_si`` a :class:`Sourced` float). Raises UnitError
        for a plain quantity that does not read, TaskFileError for an expression."""
        try:
            return parse_quantity(text)
        except UnitError:
            if not self.is_expression(text):
                raise
        expr = parse_expression(text, pos)
        value, dims = self.fold(expr, path)
        source = expr.to_text()
        return Quantity(Sourced(value, source), dims, source, value)

    def setpoint(self, text: str, pos: SourcePos, path: str) -> Quantity | Expr:
        """A setpoint as written: a quantity (as :meth:`value`), or, when it reads a
        signal (``time_in_state``, a function such as ``rate(y)``, a stored value), the
        expression the runtime evaluates every tick, its parameters folded."""
        try:
            return self.value(text, pos, path)
        except (UnitError, TaskFileError) as e:
            try:
                expr = parse_expression(text, pos)
            except TaskFileError:
                expr = None
            if expr is None:
                raise
            if not self._reads_signal(expr):
                if not isinstance(e, UnitError):
                    # A misspelt parameter keeps the parameters' message; another unknown
                    # name may be a signal or a stored value ("unknown parameter" alone
                    # misled for a store's name).
                    if not self._near_a_parameter(expr):
                        self._unknown_name(expr, path)
                    raise
                self._unknown_name(expr, path)  # not read as parameters: say which name
                # A constant expression of quantities (``3 mm + 0.5 mm``), folded.
                value, dims = self.fold(expr, path)
                source = expr.to_text()
                return Quantity(Sourced(value, source), dims, source, value)
        return self.condition(expr, path)

    def output_signals(self, output: str) -> None:
        """``output`` is declared: a setpoint may read it, and its force or moment."""
        names = (output, f"F{output}", f"M{output}")
        self.signals.update(names)
        self.output_signal_names.update(names)

    def _first_unknown(self, e: Expr) -> Name | None:
        """The first name of ``e`` (depth first) that is neither a parameter (one that
        failed to read included) nor a signal."""
        return next((n for n in walk(e) if isinstance(n, Name) and n.id not in self.params
                     and n.id not in self.failed and n.id not in self.signals
                     and n.id not in TIME_SIGNALS), None)

    def _unknown_name(self, e: Expr, path: str) -> None:
        """Raise for the first unknown name of ``e`` (``1 mm/s * tiem_in_state``), which
        would else read as a bad unit."""
        name = self._first_unknown(e)
        if name is not None:
            known = [*TIME_SIGNALS, *sorted(self.signals), *self.params]
            raise TaskFileError([Diagnostic(
                f"unknown parameter or signal '{name.id}'{did_you_mean(name.id, known)}",
                name.pos, key_path=path)])

    def _near_a_parameter(self, e: Expr) -> bool:
        """Whether the first unknown name of ``e`` is close to a declared parameter."""
        name = self._first_unknown(e)
        return name is not None and closest(name.id, list(self.params)) is not None

    def _reads_signal(self, e: Expr) -> bool:
        if isinstance(e, Call):
            return True
        if isinstance(e, Name):
            return e.id in TIME_SIGNALS or e.id in self.signals
        return any(self._reads_signal(c) for c in children(e))

    def is_expression(self, text: str) -> bool:
        """True when ``text`` is meant as a parameter expression: it names a parameter, or
        starts with a name (a quantity starts with a number)."""
        body = text.lstrip().lstrip("-(").lstrip()
        return bool(_NAME.match(body)) or any(
            n in self.params for n in _NAME.findall(text))

    def fold(self, e: Expr, path: str) -> tuple[float, Dims]:
        """The SI value and dimension of a constant expression. Raises TaskFileError."""
        try:
            return self._fold(e)
        except TypeProblem as p:
            raise TaskFileError([p.diagnostic(path)]) from p

    def _fold(self, e: Expr) -> tuple[float, Dims]:
        if isinstance(e, Num):
            return e.value_si, e.dims
        if isinstance(e, Name):
            if e.id in self.failed:
                raise TaskFileError([])  # reported where it is declared
            if e.id not in self.params:
                raise TypeProblem(self._unknown(e.id), e.pos)
            p = self.params[e.id]
            return p.value_si, p.dims
        if isinstance(e, Neg):
            v, d = self._fold(e.operand)
            return -v, d
        if isinstance(e, BinOp):
            (a, da), (b, db) = self._fold(e.left), self._fold(e.right)
            dims = arith_dims(e, da, db)
            if e.op == "/" and b == 0:
                raise TypeProblem(f"'{e.to_text()}' divides by zero", e.pos)
            value = {"+": a + b, "-": a - b, "*": a * b, "/": a / b if b else 0.0}[e.op]
            if not math.isfinite(value):
                raise TypeProblem(f"'{e.to_text()}' is not a finite number", e.pos)
            return value, dims
        raise TypeProblem(f"a value is a quantity or an expression of parameters with "
                          f"+ - * /; '{e.to_text()}' is not", e.pos)

    # --- conditions ---------------------------------------------------------------------

    def condition(self, e: Expr, path: str) -> Expr:
        """``e`` with each constant subtree that uses a parameter folded to one Num (its
        ``source`` the subtree's text). Names that are no parameter stay (signals)."""
        try:
            return self._cond(e)
        except TypeProblem as p:
            raise TaskFileError([p.diagnostic(path)]) from p

    def _constant(self, e: Expr) -> bool:
        """``e`` is arithmetic on numbers and parameters only (no signal, no call)."""
        return all(isinstance(n, Num | Neg | BinOp)
                   or (isinstance(n, Name) and (n.id in self.params or n.id in self.failed))
                   for n in walk(e))

    def _cond(self, e: Expr) -> Expr:
        # a constant's names are parameters: fold it if it has any
        if self._constant(e) and any(isinstance(n, Name) for n in walk(e)):
            value, dims = self._fold(e)
            return Num(value_si=value, dims=dims, source=e.to_text(), pos=e.pos)
        if isinstance(e, Neg):
            return e.model_copy(update={"operand": self._cond(e.operand)})
        if isinstance(e, BinOp):
            return e.model_copy(update={"left": self._cond(e.left),
                                        "right": self._cond(e.right)})
        if isinstance(e, Compare):
            return e.model_copy(update={"left": self._cond(e.left),
                                        "right": self._cond(e.right)})
        if isinstance(e, BoolOp):
            return e.model_copy(update={"operands": tuple(self._cond(o)
                                                          for o in e.operands)})
        if isinstance(e, Not):
            return e.model_copy(update={"operand": self._cond(e.operand)})
        if isinstance(e, Call) and e.fn not in OUTPUT_FUNCTIONS:
            return e.model_copy(update={"args": tuple(self._cond(a) for a in e.args)})
        return e


def check_params(task: m.Task) -> list[Diagnostic]:
    """The checks of a built task's parameters, for files and the builder alike: a
    parameter must not shadow a signal or output name (``Fz > z`` would read the parameter
    where the author meant the output); a parameter nothing uses is a warning."""
    signals = signal_dims(task)
    found = [Diagnostic(f"parameter '{name}' has the name of "
                        f"{'an output' if name in task.outputs else 'a signal'} of this "
                        f"task; a condition could not tell them apart", p.pos,
                        key_path=f"params.{name}", hint="rename the parameter")
             for name, p in task.params.items() if name in signals]
    used = set(_NAME.findall(" ".join(_texts(task))))
    return found + [Diagnostic(f"parameter '{name}' is never used", p.pos,
                               key_path=f"params.{name}", severity="warning",
                               hint="use it in a quantity or a condition, or remove it")
                    for name, p in task.params.items() if name not in used]


def _texts(node: object) -> Iterator[str]:
    """Every parameter expression text in a model: the nodes' ``param_exprs``, the
    ``source`` of folded numbers in conditions, the parameters' own values."""
    if isinstance(node, Num):
        if node.source is not None:
            yield node.source
    elif isinstance(node, m.Param):
        yield node.text
    elif isinstance(node, BaseModel):
        if isinstance(node, Node):
            yield from node.param_exprs.values()
        for name in type(node).model_fields:
            yield from _texts(getattr(node, name))
    elif isinstance(node, dict):
        for v in node.values():
            yield from _texts(v)
    elif isinstance(node, tuple):
        for v in node:
            yield from _texts(v)


def parse_overrides(pairs: list[str]) -> dict[str, str]:
    """``["push_force=30 N"]`` -> ``{"push_force": "30 N"}``. Raises OverrideFormError."""
    out: dict[str, str] = {}
    for pair in pairs:
        name, eq, value = pair.partition("=")
        name = name.strip()
        if not eq or not _WORD.match(name) or not value.strip():
            raise OverrideFormError(pair)
        out[name] = value.strip()
    return out


__all__ = ["OverrideFormError", "ParamError", "ParamTable", "check_params", "parse_overrides"]
