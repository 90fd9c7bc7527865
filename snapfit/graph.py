"""The state graph of a task: its edges, a Mermaid text, and a picture drawn with matplotlib.

:func:`state_graph` builds the graph once (nodes in file order, one edge per exit);
:func:`mermaid_text` and :func:`draw_graph` only render it. The picture is a layered
layout, top to bottom in file order: the working states in one column, success states
below it, failure states in a column to the right, so that the many failure edges do not
cross the main sequence. No graphviz: the layout is simple enough to do by hand.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

from dsl.model import Task
from dsl.tree_lowering import NODE_TIMEOUT_S, final_of
from dsl.trees import TREE_STATE
from dsl.units import TIME, format_quantity
from snapfit.errors import UsageError

EdgeKind = Literal["transition", "timeout", "failure"]
NodeKind = Literal["initial", "state", "success", "failure"]

PICTURE_SUFFIXES = (".png", ".svg")

# Edge labels in the picture are wrapped, never cut, at this many characters a line: a
# condition shown in part ("abs(error(x)) < 0.3 mm an...") hid what the edge waits for.
LABEL_CHARS = 34


class GraphError(UsageError):
    """The graph cannot be written where asked (an unknown picture format)."""


@dataclass(frozen=True)
class GraphNode:
    """A state of the machine. ``kind``: the initial state, a working state, or a final one."""

    name: str
    kind: NodeKind


@dataclass(frozen=True)
class GraphEdge:
    """One exit of a state: ``label`` is the condition, ``3 s`` for a timeout, ``fail_if``."""

    source: str
    target: str
    kind: EdgeKind
    label: str


@dataclass(frozen=True)
class StateGraph:
    """The nodes in file order (states, then final states) and every edge."""

    nodes: tuple[GraphNode, ...]
    edges: tuple[GraphEdge, ...]


def state_graph(task: Task) -> StateGraph:
    """The graph of ``task``'s state machine, edges in the order the runtime checks them."""
    nodes = [GraphNode(n, "initial" if n == task.initial else "state") for n in task.states]
    if task.tree is not None:  # '-> tree' enters the tree section (drawn on its own)
        nodes.append(GraphNode(TREE_STATE, "state"))
    nodes += [GraphNode(n, kind) for n, kind in task.final.items()]
    edges: list[GraphEdge] = []
    for name, st in task.states.items():
        if st.fail_if and st.on_failure is not None:
            conds = "; ".join(c.to_text() for c in st.fail_if)
            edges.append(GraphEdge(name, st.on_failure, "failure", f"fail_if {conds}"))
        for tr in st.transitions:
            edges.append(GraphEdge(name, tr.target, "transition", tr.condition.to_text()))
        if st.timeout is not None:
            edges.append(GraphEdge(name, st.timeout.target, "timeout",
                                   f"after {format_quantity(st.timeout.after_s, TIME)}"))
    if task.tree is not None:  # its leaves end the run in the first final of their kind
        kinds = {n.result for _, n in task.tree.root.walk() if n.result is not None}
        timeout = f"an element over {format_quantity(NODE_TIMEOUT_S, TIME)}"
        for kind in ("success", "failure"):
            # An element that outlasts its timeout ends a tree in failure, leaves or none.
            # A failure leaf is re-planned from (docs/elements.md): the run ends there only
            # when the re-plan finds no element to go on with, or with --no-replan.
            label = ("a success leaf" if kind == "success" else
                     f"a failure leaf no re-plan goes on from, or {timeout}" if kind in kinds
                     else timeout)
            if kind == "success" and kind not in kinds:
                continue
            try:
                final = final_of(task, kind)
            except ValueError:  # no final state of the kind: check reports it
                continue
            edges.append(GraphEdge(TREE_STATE, final,
                                   "transition" if kind == "success" else "failure", label))
    return StateGraph(tuple(nodes), tuple(edges))


# --- Mermaid ---------------------------------------------------------------------------


def _mermaid_label(text: str) -> str:
    # A colon starts the label; '#' starts an entity code in Mermaid: keep both out.
    return text.replace(":", " ").replace("#", " ")


def mermaid_text(graph: StateGraph) -> str:
    """The graph as a Mermaid ``stateDiagram-v2``: final states end in ``[*]``."""
    lines = ["stateDiagram-v2"]
    kinds = {n.name: n.kind for n in graph.nodes}
    for n in graph.nodes:
        if n.kind == "initial":
            lines.append(f"    [*] --> {n.name}")
    for e in graph.edges:
        lines.append(f"    {e.source} --> {e.target} : {_mermaid_label(e.label)}")
    for n in graph.nodes:
        if n.kind in ("success", "failure"):
            lines.append(f"    {n.name} --> [*]")
    lines.append("    classDef success fill:#d8f0d8,stroke:#2e7d32")
    lines.append("    classDef failure fill:#f8d8d8,stroke:#c62828")
    for kind in ("success", "failure"):
        names = [n for n, k in kinds.items() if k == kind]
        if names:
            lines.append(f"    class {','.join(names)} {kind}")
    return "\n".join(lines) + "\n"


# --- picture ---------------------------------------------------------------------------

_FILL = {"initial": "#dde8f8", "state": "#f4f4f4", "success": "#d8f0d8", "failure": "#f8d8d8"}
_EDGE = {"border": "#444444", "success": "#2e7d32", "failure": "#c62828"}
_EDGE_COLOUR: dict[EdgeKind, str] = {"transition": "#222222", "timeout": "#8a6d00",
                                     "failure": "#c62828"}
_BOX_W, _BOX_H, _ROW = 2.6, 0.5, 1.1


def _wrapped(text: str, width: int = LABEL_CHARS) -> str:
    """The whole label, broken at spaces into lines of at most ``width`` characters."""
    return textwrap.fill(text, width, break_long_words=False, break_on_hyphens=False)


def layout(graph: StateGraph) -> dict[str, tuple[float, float]]:
    """Box centres: working states down column 0 in file order, success finals below,
    failure finals in column 1 at mid height."""
    work = [n for n in graph.nodes if n.kind in ("initial", "state")]
    ok = [n for n in graph.nodes if n.kind == "success"]
    bad = [n for n in graph.nodes if n.kind == "failure"]
    pos: dict[str, tuple[float, float]] = {}
    for i, n in enumerate(work):
        pos[n.name] = (0.0, -i * _ROW)
    bottom = -len(work) * _ROW
    for j, n in enumerate(ok):
        pos[n.name] = (j * (_BOX_W + 0.6), bottom)
    mid = bottom / 2
    for j, n in enumerate(bad):
        pos[n.name] = (_BOX_W + 3.4, mid - (j - (len(bad) - 1) / 2) * 1.5 * _ROW)
    return pos


def _merged(graph: StateGraph) -> dict[tuple[str, str], list[GraphEdge]]:
    """Edges grouped by (source, target): one arrow per pair, its labels joined."""
    out: dict[tuple[str, str], list[GraphEdge]] = {}
    for e in graph.edges:
        out.setdefault((e.source, e.target), []).append(e)
    return out


def _label(edges: list[GraphEdge], width: int = LABEL_CHARS) -> str:
    """Every exit between two states, each whole (a fail_if with its conditions), one
    paragraph each."""
    return "\n".join(_wrapped(e.label, width) for e in edges)


def draw_graph(graph: StateGraph, path: Path, title: str) -> Path:
    """Draw the graph into ``path``: PNG or SVG, chosen by the file's extension."""
    pos = layout(graph)
    kinds = {n.name: n.kind for n in graph.nodes}
    n_rows = 1 + max(round(-y / _ROW) for _, y in pos.values())
    fig = Figure(figsize=(10.5, 0.75 * n_rows + 1.2))
    ax = fig.add_axes((0.0, 0.0, 1.0, 0.94))
    ax.set_axis_off()
    xs = [x for x, _ in pos.values()]
    ax.set_xlim(min(xs) - _BOX_W / 2 - 3.2, max(xs) + _BOX_W / 2 + 0.4)
    ax.set_ylim(-(n_rows - 1) * _ROW - 0.6, 0.6)
    fig.suptitle(title, fontsize=11)
    for name, (x, y) in pos.items():
        kind = kinds[name]
        final = kind in ("success", "failure")
        ax.add_patch(FancyBboxPatch(
            (x - _BOX_W / 2, y - _BOX_H / 2), _BOX_W, _BOX_H, boxstyle="round,pad=0.04",
            fc=_FILL[kind], ec=_EDGE.get(kind, _EDGE["border"]), lw=2.6 if final else 1.1))
        text = f"{name}\n({kind})" if final else name
        ax.text(x, y, text, ha="center", va="center", fontsize=9,
                fontweight="bold" if kind == "initial" else "normal")
        if kind == "initial":
            ax.annotate("", xy=(x, y + _BOX_H / 2 + 0.02), xytext=(x, y + _BOX_H / 2 + 0.32),
                        arrowprops={"arrowstyle": "-|>", "color": "#222222"})
    order = {n.name: i for i, n in enumerate(graph.nodes)}
    for (src, dst), edges in _merged(graph).items():
        _draw_edge(ax, pos[src], pos[dst], order[dst] - order[src], edges, kinds[dst])
    ax.text(ax.get_xlim()[0] + 0.1, ax.get_ylim()[0] + 0.1,
            "edges: black 'until' condition, olive timeout, red fail_if",
            fontsize=7.5, color="#555555", ha="left", va="bottom")
    fig.savefig(path, dpi=120)
    return path


def _draw_edge(ax: Axes, a: tuple[float, float], b: tuple[float, float], step: int,
               edges: list[GraphEdge], target_kind: NodeKind) -> None:
    colour = _EDGE_COLOUR[edges[0].kind] if target_kind == "failure" else "#222222"
    (x0, y0), (x1, y1) = a, b
    # Between two rows of the column there is room across, not down: wider lines there.
    label = _label(edges, 2 * LABEL_CHARS if x0 == x1 and step == 1 else LABEL_CHARS)
    if target_kind == "failure":
        start, end, rad = (x0 + _BOX_W / 2, y0), (x1 - _BOX_W / 2, y1), 0.0
        lx, ly, ha = x0 + _BOX_W / 2 + 0.1, y0 + 0.08, "left"
    elif x0 == x1 and step == 1:
        start, end, rad = (x0, y0 - _BOX_H / 2), (x1, y1 + _BOX_H / 2), 0.0
        lx, ly, ha = x0 + 0.1, (y0 + y1) / 2, "left"
    else:
        # A skip or a back edge: an arc on the left of the column, its label beside it.
        start, end = (x0 - _BOX_W / 2, y0), (x1 - _BOX_W / 2, y1)
        rad = 0.45 if y1 < y0 else -0.45
        bulge = 0.45 * abs(y1 - y0) / 2
        lx, ly, ha = x0 - _BOX_W / 2 - bulge - 0.1, (y0 + y1) / 2, "right"
    arrow = FancyArrowPatch(start, end, arrowstyle="-|>", mutation_scale=12, lw=1.0,
                            color=colour, connectionstyle=f"arc3,rad={rad}",
                            shrinkA=2, shrinkB=2, alpha=0.8 if target_kind == "failure" else 1)
    ax.add_patch(arrow)
    ax.text(lx, ly, label, fontsize=7.5, ha=ha, va="center", color=colour,
            bbox={"fc": "white", "ec": "none", "pad": 0.5, "alpha": 0.85})


def write_graph(task: Task, path: Path, tree_depth: int | None = None) -> tuple[Path, ...]:
    """Write the picture (``.png`` or ``.svg``) and the Mermaid text (``.mmd``) beside it;
    for a task with a tree also the tree's picture (:func:`snapfit.tree_graph.tree_path`),
    ``tree_depth`` elements deep (None: :data:`snapfit.tree_graph.MAX_DEPTH`)."""
    if path.suffix.lower() not in PICTURE_SUFFIXES:
        raise GraphError(f"graph picture must end in .png or .svg, got '{path.name}'")
    graph = state_graph(task)
    mmd = path.with_suffix(".mmd")
    written = [path, mmd]
    try:
        draw_graph(graph, path, f"task '{task.task}': states")
        mmd.write_text(mermaid_text(graph), encoding="utf-8")
        if task.tree is not None:  # the tree beside the states it is lowered onto
            from snapfit.tree_graph import MAX_DEPTH, draw_tree, tree_path

            written.append(draw_tree(task.tree, tree_path(path),
                                     f"task '{task.task}': its task sequence tree",
                                     MAX_DEPTH if tree_depth is None else tree_depth))
    except OSError as e:
        raise GraphError(f"cannot write {e.filename or path}: {e.strerror or e}") from e
    return tuple(written)


__all__ = ["PICTURE_SUFFIXES", "GraphEdge", "GraphError", "GraphNode", "StateGraph",
           "draw_graph", "layout", "mermaid_text", "state_graph", "write_graph"]
