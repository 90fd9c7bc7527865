"""Stored values: ``store NAME = EXPR [on exit]``, read the same way by both syntaxes.

``.task``: a statement of a state. YAML: a state's ``store`` list of the same texts,
``store: ["wall_y = y on exit"]``. The expression is any quantity expression of signals
(``y``, ``Fz``, ``travel(z)``, an earlier stored value), its parameters folded; the value
is kept when the state is entered, or with ``on exit`` when a transition leaves it (the
value as that transition fired). The name is then a signal (``dsl.signal_typing``).
"""

from __future__ import annotations

import re
from collections.abc import Collection

from dsl import model as m
from dsl.errors import Diagnostic, SourcePos, TaskFileError
from dsl.expression_parser import parse_expression
from dsl.params import ParamTable
from dsl.signal_typing import TIME_SIGNALS

# One '=' after the name: 'top_z == z' is a comparison, not a store.
_STORE = re.compile(r"\s*([A-Za-z_][A-Za-z0-9_]*)\s*=(?!=)(.*?)(\s+on\s+exit)?\s*\Z", re.S)


def store_text(store: m.Store) -> str:
    """``wall_y = y on exit``: how both syntaxes write a store."""
    return f"{store.name} = {store.expr.to_text()}" + (" on exit" if store.when == "exit"
                                                         else "")


def taken(name: str, params: Collection[str], signals: Collection[str]) -> str | None:
    """Why ``name`` cannot name a stored value (a parameter or a signal of the task: an
    output, its force or moment, a time signal), None if it may. The readers ask it with
    what is declared so far, at the store, so that the error comes with the file's other
    reading errors; :func:`store_diagnostics` asks it again of the whole task (a task built
    in code, an output declared below the state)."""
    if name in params:
        what = "a parameter"
    elif name in signals or name in TIME_SIGNALS:
        what = "a signal"
    else:
        return None
    return f"'{name}' is {what} of this task; a stored value needs a name of its own"


def taken_when_read(name: str, table: ParamTable) -> str | None:
    """:func:`taken` with what ``table`` has read so far (a parameter that failed to read
    is a parameter too)."""
    return taken(name, table.params.keys() | table.failed, table.output_signal_names)


def read_store(text: str, pos: SourcePos, path: str, table: ParamTable) -> m.Store:
    """A store written as text (YAML's list items). Raises TaskFileError."""
    found = _STORE.match(text)
    if found is None or not found.group(2).strip():
        raise TaskFileError([Diagnostic(
            f"a store is 'NAME = EXPRESSION' or 'NAME = EXPRESSION on exit'; got '{text}'",
            pos, key_path=path,
            hint="a store keeps a value with one '=' ('==' compares, in a condition): "
                 "e.g. 'wall_y = y on exit'" if "==" in text else "e.g. 'wall_y = y on exit'")])
    name, body, on_exit = found.group(1), found.group(2), found.group(3)
    why = taken_when_read(name, table)
    if why is not None:
        raise TaskFileError([Diagnostic(why, SourcePos(pos.file, pos.line,
                                                       pos.col + found.start(1)),
                                        key_path=path)])
    offset = found.start(2)
    at = SourcePos(pos.file, pos.line, pos.col + offset)
    expr = table.condition(parse_expression(body, at), path)
    table.signals.add(name)  # later setpoints may read it
    return m.Store(name=name, expr=expr, when="exit" if on_exit else "entry", pos=pos)


def store_diagnostics(task: m.Task) -> list[Diagnostic]:
    """A store's name must be new (no output, signal or parameter); one name keeps one
    dimension; its expression is a quantity of the task's signals."""
    from dsl.dimension_rules import BOOL, TypeProblem
    from dsl.signal_typing import Context, infer, output_dims, signal_dims

    found: list[Diagnostic] = []
    outs = output_dims(task)
    sig = signal_dims(task)
    base = signal_dims(task.model_copy(update={"states": {}}))  # the signals without stores
    for sname, state in task.states.items():
        kept: dict[tuple[str, str], int] = {}  # (name, when) -> the store that keeps it
        for i, st in enumerate(state.stores):
            path = f"states.{sname}.store[{i}]"
            first = kept.setdefault((st.name, st.when), i)
            if first != i:  # both keep at one moment: the first value is lost
                at = f"on {st.when}" if st.when == "exit" else "on entry"
                found.append(Diagnostic(
                    f"'{st.name}' is stored twice {at} in state '{sname}' (store[{first}] "
                    "and this one): the second overwrites the first at once; give each "
                    "value a name of its own", st.pos, key_path=path))
                continue
            why = taken(st.name, task.params, base)
            if why is not None:
                found.append(Diagnostic(why, st.pos, key_path=path))
                continue
            try:
                t = infer(st.expr, Context(sig, outs, params=tuple(task.params)))
            except TypeProblem as p:
                found.append(p.diagnostic(path))
                continue
            if t == BOOL:
                found.append(Diagnostic(f"a stored value is a quantity; '{st.expr.to_text()}' "
                                        "is a condition", st.expr.pos or st.pos, key_path=path))
            elif sig.get(st.name) != t:
                found.append(Diagnostic(f"'{st.name}' is stored with another dimension "
                                        "elsewhere; one name keeps one kind of value", st.pos,
                                        key_path=path))
    return found
