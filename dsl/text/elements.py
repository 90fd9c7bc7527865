"""The ``element`` blocks of ``.task`` files (``dsl.elements``), read and written.

::

    element Downward "5 mm down, y and theta compliant":
        compliant y stiffness 0.01 N/m gain 0.5 mm/s/N
        force z 12 N gain 1 mm/s/N
        hold x phi
        free psi
        step z -5 mm
        stop Fz > 10 N
        stop abs(Mtheta) > 1 N m

The constraints and ``free`` lines are a state's (``dsl.text.states``); ``step OUT Q``
is the step size along one output; each ``stop CONDITION`` a stop threshold. Key paths
are the YAML ones (``elements.Downward.constraints.z.force``, ``elements.Downward.step``,
``elements.Downward.free[0]``, ``elements.Downward.stop[0]``), so errors point at the same
words in both syntaxes.
"""

from __future__ import annotations

from lark import Token, Tree

from dsl.elements import Element, ElementStep
from dsl.expression_tree import Expr
from dsl.fields import q_of
from dsl.text.reader import Builder, Skip
from dsl.text.states import StateFields


def read_element(b: Builder, tree: Tree[Token], path: str) -> Element:
    """One ``element NAME "description":`` block."""
    name = str(tree.children[0])
    s = StateFields(b, name, path, kind="element")
    stops: list[Expr] = []
    step = None
    seen: dict[str, Tree[Token] | Token] = {}

    def statement(item: Tree[Token]) -> None:
        nonlocal step
        if item.data == "free":
            s.free_line(item)
        elif item.data == "step":
            sub = f"{path}.step"
            b.once(seen, "step", item, f"the step of element '{name}'", sub)
            b.mark(sub, item)
            out, qty = item.children
            assert isinstance(out, Token)
            b.mark(f"{sub}.output", out, anchor=False)
            value = b.keep(qty, sub, q_of(ElementStep, "distance_si"))
            step = b.build(ElementStep, {"output": str(out), "distance_si": value}, item, sub)
        else:
            sub = f"{path}.stop[{len(stops)}]"
            b.mark(sub, item)
            b.out.source.values.setdefault(f"{path}.stop", b.pos(item))
            stops.append(b.expr(item.children[0], sub))

    failed = s.read_body(tree, statement)
    if step is None and not failed:
        b.fail(tree, f"element '{name}' has no step: write 'step OUTPUT DISTANCE' (e.g. "
               "'step z -5 mm'), the travel that ends it", f"{path}.step")
        failed = True
    if failed:
        raise Skip(path)
    fields = {**s.fields, "constraints": s.constraints, "free": tuple(s.free), "step": step,
              "stops": tuple(stops)}
    out_el: Element = b.build(Element, fields, tree, path, {"stops": "stop"})
    return out_el


__all__ = ["read_element"]
