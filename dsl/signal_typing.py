"""Signals, functions and the static typing of expressions.

A condition may read, for a task:

- each output by name: its value, a length [m] or an angle [rad];
- ``F<out>``: the contact force along a length output [N] (``Fz``), and ``M<out>``: the
  moment about an angle output [N m] (``Mpsi``);
- ``time_in_state`` and ``time`` [s];
- the functions in :data:`FUNCTIONS`.

Typing is dimensional: a comparison needs equal dimensions, ``and``/``or``/``not`` need
conditions, and a condition must be true or false. Output expressions may only combine one
chain's feature coordinates with ``+ - * /`` and numbers. The types and the rules that
combine them are ``dsl.dimension_rules``'; this module applies them to a task's signals.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from dsl.chains import Chain, coord_is_angle
from dsl.dimension_rules import (
    BOOL,
    ExprType,
    TypeProblem,
    arith_dims,
    compare_dims,
    mismatch_text,
    same_dims,
    snap_dims,
    type_words,
)
from dsl.errors import TaskFileError
from dsl.expression_tree import BinOp, BoolOp, Call, Compare, Expr, Keyword, Name, Neg, Not, Num
from dsl.model import Task
from dsl.name_suggestions import did_you_mean, unknown
from dsl.units import (
    ANGLE,
    DIMENSIONLESS,
    FORCE,
    FORCE_GAIN,
    LENGTH,
    RATE,
    TIME,
    TORQUE,
    TORQUE_GAIN,
    UNITS,
    Dims,
    dims_words,
    div,
    mul,
)

TIME_SIGNALS = ("time_in_state", "time")

# The functions a condition may call, with the text the language reference shows.
FUNCTIONS: dict[str, str] = {
    "abs": "abs(e): the magnitude of e, same dimension",
    "min": "min(a, b): the smaller of two quantities of one dimension",
    "max": "max(a, b): the larger of two quantities of one dimension",
    "travel": "travel(out): how far output out has moved since the state was entered",
    "error": "error(out): setpoint minus value of a position or hold output",
    "snap": "snap(F, drop, window): F fell by more than drop within window [s]; "
            "snap(model=\"FILE\"): the learned snap test of a model file",
    "rate": "rate(out): how fast output out changes (its velocity, over the last 10 ms)",
    "stalled": "stalled(out, bound, time): abs(rate(out)) stayed below bound for time [s]",
    "entries": "entries(state): how many times the state has been entered in this run",
}
# The keyword argument that names a learned model file, and the function that takes it.
MODEL_KEYWORD = "model"


def snap_model_path(call: Call) -> Keyword | None:
    """The ``model="..."`` of ``snap(model="...")`` (the learned snap test), else None."""
    if call.fn == "snap" and len(call.args) == 1 and isinstance(call.args[0], Keyword):
        return call.args[0]
    return None


def chain_of(task: Task, coord: str) -> tuple[str, Chain] | None:
    """The chain (name, chain) whose transforms declare ``coord``, or None."""
    for name, chain in task.chains.items():
        if coord in chain.feature_coords() or coord in chain.uncertainty_coords():
            return name, chain
    return None


def _coord_dims(chain: Chain, coord: str) -> Dims:
    return ANGLE if coord_is_angle(chain, coord) else LENGTH


def output_expr_dims(expr: Expr, task: Task) -> Dims:
    """Dimension of an output expression; raises TypeProblem where it is not valid.

    Only one chain's feature coordinates, numbers and ``+ - * /`` (and unary minus).
    """
    chains: dict[str, str] = {}

    def walk(e: Expr) -> Dims:
        if isinstance(e, Num):
            return e.dims
        if isinstance(e, Name):
            found = chain_of(task, e.id)
            if found is None:
                coords = [c for ch in task.chains.values() for c in ch.feature_coords()]
                raise TypeProblem(unknown("coordinate", e.id, coords, "feature coordinates"),
                                  e.pos)
            chain_name, chain = found
            if e.id not in chain.feature_coords():
                raise TypeProblem(
                    f"'{e.id}' is an uncertainty coordinate of chain '{chain_name}'; outputs "
                    f"use feature coordinates: {', '.join(chain.feature_coords())}", e.pos)
            chains.setdefault(chain_name, e.id)
            if len(chains) > 1:
                a, b = list(chains)
                raise TypeProblem(f"an output uses one chain; '{chains[a]}' is in chain '{a}' "
                                  f"and '{e.id}' in chain '{b}'", e.pos)
            return _coord_dims(chain, e.id)
        if isinstance(e, Neg):
            return walk(e.operand)
        if isinstance(e, BinOp):
            left, right = walk(e.left), walk(e.right)
            if e.op in "+-" and left != right:
                raise TypeProblem(mismatch_text(e, left, right), e.pos)
            if e.op == "*":
                return mul(left, right)
            if e.op == "/":
                return div(left, right)
            return left
        raise TypeProblem(f"an output is built from feature coordinates, numbers and + - * /; "
                          f"'{e.to_text()}' is not allowed there", e.pos)

    return walk(expr)


def output_dims(task: Task) -> dict[str, Dims]:
    """Dimension of every output's value; outputs whose expression is invalid are left out."""
    dims: dict[str, Dims] = {}
    for name, out in task.outputs.items():
        try:
            dims[name] = output_expr_dims(out.expr, task)
        except TypeProblem:
            continue
    return dims


def constraint_dims(mode: str, field: str, out: Dims) -> Dims | None:
    """The dimension of a constraint's quantity on an output of dimension ``out``: ``field``
    is the mode's own key (``position``, ``velocity``, ``force``), ``gain`` or ``stiffness``.
    None where the mode does not apply to such an output. The one rule, for the readers'
    unit checks (``dsl.checks``), both writers and the builder."""
    if mode in ("position", "hold", "wiggle"):
        return RATE if field == "gain" else out
    if mode == "velocity":
        return div(out, TIME)
    effort = {LENGTH: FORCE, ANGLE: TORQUE}.get(out)
    if effort is None:
        return None
    if field == "gain":
        return FORCE_GAIN if out == LENGTH else TORQUE_GAIN
    if field == "stiffness":
        return div(effort, out)
    return effort


def signal_dims(task: Task) -> dict[str, Dims]:
    """Every name a condition may read, with its dimension, in a stable order."""
    outs = output_dims(task)
    sig: dict[str, Dims] = dict(outs)
    for name, d in outs.items():
        if d == LENGTH:
            sig[f"F{name}"] = FORCE
        elif d == ANGLE:
            sig[f"M{name}"] = TORQUE
    for name in TIME_SIGNALS:
        sig[name] = TIME
    # Stored values (dsl.model.Store), typed in the order the states keep them.
    ctx = Context(sig, outs)
    for state in task.states.values():
        for st in state.stores:
            if st.name in sig:
                continue  # a name taken, or kept twice: dsl.stored_checks says so
            try:
                t = infer(st.expr, ctx)
            except TypeProblem:
                continue
            if t != BOOL:
                sig[st.name] = t
    return sig


@dataclass
class Context:
    """What typing a condition needs: the signals and outputs, and a hook for calls.

    ``on_output_call`` is told of every ``travel(out)`` / ``error(out)``, so that checks
    can look at the mode of ``out`` in the state at hand.
    """

    signals: dict[str, Dims]
    outputs: dict[str, Dims]
    on_output_call: Callable[[Call, str], None] | None = None
    # The task's parameters, for the "did you mean" of a name that is neither a signal nor
    # a parameter (a parameter's name is folded away before typing: dsl.params).
    params: tuple[str, ...] = ()


def _numeric(e: Expr, ctx: Context, what: str) -> Dims:
    t = infer(e, ctx)
    if t == BOOL:
        raise TypeProblem(f"{what} needs a quantity; '{e.to_text()}' is a condition", e.pos)
    return t


def _output_arg(call: Call, ctx: Context) -> str:
    if len(call.args) != 1 or not isinstance(call.args[0], Name):
        raise TypeProblem(f"{call.fn}() takes one output name, e.g. {call.fn}(z)", call.pos)
    out = call.args[0].id
    if out not in ctx.outputs:
        raise TypeProblem(unknown("output", out, list(ctx.outputs), "outputs"), call.args[0].pos)
    if ctx.on_output_call is not None:
        ctx.on_output_call(call, out)
    return out


def _arity(call: Call, n: int, shape: str) -> None:
    if len(call.args) != n:
        raise TypeProblem(f"{call.fn}() takes {n} argument{'s' if n > 1 else ''}: {shape}; "
                          f"got {len(call.args)}", call.pos)


def _call(call: Call, ctx: Context) -> ExprType:
    if call.fn not in FUNCTIONS:
        raise TypeProblem(unknown("function", call.fn, list(FUNCTIONS), "functions"), call.pos)
    keywords = [a for a in call.args if isinstance(a, Keyword)]
    if keywords and call.fn != "snap":
        raise TypeProblem(f"{call.fn}() takes no keyword argument; only "
                          f"snap({MODEL_KEYWORD}=\"FILE\") names a file", keywords[0].pos)
    if call.fn == "abs":
        _arity(call, 1, "abs(e)")
        return _numeric(call.args[0], ctx, "abs()")
    if call.fn in ("min", "max"):
        _arity(call, 2, f"{call.fn}(a, b)")
        return same_dims(call, _numeric(call.args[0], ctx, f"{call.fn}()"),
                         _numeric(call.args[1], ctx, f"{call.fn}()"))
    if call.fn in ("travel", "error"):
        return ctx.outputs[_output_arg(call, ctx)]
    if keywords:
        return _snap_model(call, keywords)
    if call.fn in ("rate", "stalled"):
        return _motion(call, ctx)
    if call.fn == "entries":  # the state's name is checked by dsl.cycle_checks
        if len(call.args) != 1 or not isinstance(call.args[0], Name):
            raise TypeProblem("entries() takes one state name, e.g. entries(push)", call.pos)
        return DIMENSIONLESS
    _arity(call, 3, "snap(F, drop, window)")
    snap_dims(call, *(_numeric(a, ctx, "snap()") for a in call.args))
    # The detector is set up once, before the run: its drop and window are numbers, not
    # signals, and both positive (and finite: a window is counted in control ticks).
    for arg, what in ((call.args[1], "drop"), (call.args[2], "window")):
        if not isinstance(arg, Num) or not 0 < arg.value_si < math.inf:
            raise TypeProblem(f"the {what} of snap() must be a positive number with a unit, "
                              f"like 8 N or 20 ms; got '{arg.to_text()}'", arg.pos)
    return BOOL


def _motion(call: Call, ctx: Context) -> ExprType:
    """``rate(out)``: the output's dimension per second; ``stalled(out, bound, time)``: a
    condition whose bound is such a rate and whose time is a positive number of seconds."""
    if call.fn == "rate":
        return div(ctx.outputs[_output_arg(call, ctx)], TIME)
    _arity(call, 3, "stalled(out, bound, time)")
    first = Call(fn="rate", args=call.args[:1], pos=call.pos)
    want = div(ctx.outputs[_output_arg(first, ctx)], TIME)
    bound = _numeric(call.args[1], ctx, "stalled()")
    if bound != want:
        raise TypeProblem(f"the bound of stalled() is a rate of '{call.args[0].to_text()}', "
                          f"{dims_words(want)}; got {dims_words(bound)}", call.args[1].pos)
    window = call.args[2]
    if not isinstance(window, Num) or window.dims != TIME or not 0 < window.value_si < math.inf:
        raise TypeProblem(f"the time of stalled() must be a positive time such as 0.2 s; got "
                          f"'{window.to_text()}'", window.pos)
    return BOOL


def _snap_model(call: Call, keywords: list[Keyword]) -> ExprType:
    """``snap(model="FILE")``: the learned test of a model file and nothing else. The file
    itself is read before the run, by the runtime (the model format is learn's)."""
    kw = keywords[0]
    if kw.name != MODEL_KEYWORD:
        raise TypeProblem(f"snap() has no keyword '{kw.name}'; the learned snap test is "
                          f"snap({MODEL_KEYWORD}=\"FILE\")", kw.pos)
    if len(call.args) != 1:
        raise TypeProblem(f"snap({MODEL_KEYWORD}=\"FILE\") takes the model file alone; the "
                          "threshold test is snap(F, drop, window)", call.pos)
    if not kw.value.strip():
        raise TypeProblem("the model file of snap() is empty; name a file, e.g. "
                          "snap(model=\"models/snap.json\")", kw.pos)
    return BOOL


def _effort_twin(name: str, signals: Mapping[str, ExprType]) -> str:
    """`` (did you mean 'Mpsi'? ...)`` for ``Fpsi`` when the task has ``Mpsi`` (a moment
    about an angle output is M..., a force along a length output F...), else ``""``:
    the closest name by spelling would be the output ``psi``, a position."""
    if name[:1] in ("F", "M") and name not in signals:
        other = ("M" if name[0] == "F" else "F") + name[1:]
        if other in signals:
            kind = "a moment about an angle output" if other[0] == "M" else \
                "a force along a length output"
            return f" (did you mean '{other}'? {kind} is {other[0]}<output>)"
    return ""


def _unit_as_name(name: str) -> str:
    """The hint for a name that is a unit symbol (``8 /s * 1 mm``: the ``s`` after a ``/``
    with no number before it reads as a name), else ``""``."""
    if name not in UNITS:
        return ""
    return (f" ('{name}' is a unit, read here as a name: a unit follows its number, "
            f"'8 Hz' for a rate, '5 mm/s', '2 N m')")


def infer(e: Expr, ctx: Context) -> ExprType:
    """The type of ``e``: a dimension, or BOOL for a condition. Raises TypeProblem."""
    if isinstance(e, Num):
        return e.dims
    if isinstance(e, Name):
        twin = _effort_twin(e.id, ctx.signals) or _unit_as_name(e.id)
        if e.id not in ctx.signals and ctx.params:
            near = twin or did_you_mean(e.id, [*ctx.signals, *ctx.params])
            raise TypeProblem(
                f"unknown signal or parameter '{e.id}'{near}; signals are "
                f"{', '.join(ctx.signals)}; parameters are {', '.join(ctx.params)}", e.pos)
        if e.id not in ctx.signals:
            message = unknown("signal", e.id, list(ctx.signals), "signals", suggest=not twin)
            raise TypeProblem(message.replace(f"'{e.id}';", f"'{e.id}'{twin};", 1), e.pos)
        return ctx.signals[e.id]
    if isinstance(e, Neg):
        return _numeric(e.operand, ctx, "'-'")
    if isinstance(e, BinOp):
        return arith_dims(e, _numeric(e.left, ctx, f"'{e.op}'"),
                          _numeric(e.right, ctx, f"'{e.op}'"))
    if isinstance(e, Compare):
        compare_dims(e, infer(e.left, ctx), infer(e.right, ctx))
        return BOOL
    if isinstance(e, BoolOp | Not):
        word = "not" if isinstance(e, Not) else e.op
        operands = (e.operand,) if isinstance(e, Not) else e.operands
        for o in operands:
            t = infer(o, ctx)
            if t != BOOL:
                raise TypeProblem(f"'{word}' joins conditions; '{o.to_text()}' is "
                                  f"{type_words(t)}", o.pos)
        return BOOL
    if isinstance(e, Keyword):
        raise TypeProblem(f"'{e.to_text()}' stands only as an argument of a call",
                          e.pos)  # pragma: no cover - the grammar puts it in a call
    return _call(e, ctx)


def check_condition(e: Expr, ctx: Context) -> None:
    """Raise TypeProblem unless ``e`` is a well-typed condition (true or false)."""
    t = infer(e, ctx)
    if t != BOOL:
        raise TypeProblem(f"a condition must be true or false; '{e.to_text()}' is "
                          f"{type_words(t)}", e.pos, hint="compare it, e.g. 'Fz > 5 N'")


def expr_dims(expr: Expr, task: Task) -> ExprType:
    """The type of a condition or quantity expression of ``task``: dims, or ``"bool"``.

    For the runtime, which compiles conditions once before a run. Raises TaskFileError
    when the expression is not well typed.
    """
    ctx = Context(signal_dims(task), output_dims(task))
    try:
        return infer(expr, ctx)
    except TypeProblem as p:
        raise TaskFileError([p.diagnostic()]) from p
