"""The picture of a task's ``tree`` section, for ``explain --graph`` (beside the state graph).

A designed tree has hundreds of leaves (the shipped peg tree about 300), so the picture
shows the tree to ``max_depth`` elements: root left, one column per element, each edge
with the observation label that takes it; a subtree below the depth bound is one grey box
that says how many elements and leaves it holds. Success leaves are green, failure leaves
red.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from dsl.trees import TaskTree, TreeNode

if TYPE_CHECKING:
    from matplotlib.figure import Figure

MAX_DEPTH = 4
"""Elements drawn along a path before the rest of a subtree is summarised in one box."""

_FILL = {"element": "#dde8f5", "success": "#d6f0d0", "failure": "#f6d2d2", "more": "#eeeeee"}


def _count(node: TreeNode) -> tuple[int, int]:
    """(elements, leaves) of the subtree at ``node``."""
    if node.element is None:
        return 0, 1
    elements, leaves = 1, 0
    for child in node.branches.values():
        e, le = _count(child)
        elements, leaves = elements + e, leaves + le
    return elements, leaves


def tree_path(picture: Path) -> Path:
    """Where ``explain --graph PICTURE`` draws the tree: ``PICTURE`` with ``_tree``."""
    return picture.with_name(f"{picture.stem}_tree{picture.suffix}")


def draw_tree(tree: TaskTree, path: Path, title: str, max_depth: int = MAX_DEPTH) -> Path:
    """Draw ``tree`` into ``path`` (PNG or SVG by its extension); return ``path``."""
    tree_figure(tree, title, max_depth).savefig(path, dpi=110)
    return path


def tree_figure(tree: TaskTree, title: str, max_depth: int = MAX_DEPTH) -> Figure:
    """The picture of ``tree`` (see the module docstring), titled ``title``."""
    # matplotlib on first use: the CLI reads MAX_DEPTH from here at start-up
    from matplotlib.figure import Figure
    from matplotlib.patches import FancyBboxPatch

    boxes: list[tuple[int, float, str, str]] = []  # column, row, text, kind
    edges: list[tuple[int, float, int, float, str]] = []
    next_row = [0.0]

    def place(node: TreeNode, depth: int) -> float:
        kind: str
        text: str
        if node.element is None:
            row, kind, text = next_row[0], node.result or "failure", node.result or ""
            next_row[0] += 1.0
        elif depth >= max_depth:
            elements, leaves = _count(node)
            row, kind = next_row[0], "more"
            text = (f"{node.element} ...\n({elements} element{'s' * (elements != 1)}, "
                    f"{leaves} lea{'f' if leaves == 1 else 'ves'})")
            next_row[0] += 1.0
        else:
            kids = [(label, place(child, depth + 1)) for label, child in node.branches.items()]
            row, kind, text = sum(r for _, r in kids) / len(kids), "element", node.element
            edges.extend((depth, row, depth + 1, r, label) for label, r in kids)
        boxes.append((depth, row, text, kind))
        return row

    place(tree.root, 0)
    columns = 1 + max(c for c, _, _, _ in boxes)
    height_in = 1.2 + 0.42 * next_row[0]
    fig = Figure(figsize=(1.5 + 2.6 * columns, height_in))
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0 - 0.45 / height_in))  # 0.45 in for the title
    ax.set_axis_off()
    ax.set_xlim(-0.8, columns - 0.2)
    ax.set_ylim(next_row[0] - 0.4, -0.8)
    # At 0.1 in from the top, inside the band left for it: suptitle's default (2 % of the
    # height below the top) lands among the first rows of a tall tree.
    fig.suptitle(title, fontsize=10, y=1.0 - 0.1 / height_in, va="top")
    for x0, y0, x1, y1, label in edges:
        ax.plot([x0 + 0.35, x1 - 0.35], [y0, y1], "-", color="0.55", lw=0.7)
        ax.text(x1 - 0.38, y1 - 0.12, label, fontsize=6.5, ha="right", va="bottom",
                color="#333333")
    for x, y, text, kind in boxes:
        ax.add_patch(FancyBboxPatch((x - 0.35, y - 0.2), 0.7, 0.4, boxstyle="round,pad=0.02",
                                    fc=_FILL[kind], ec="0.3", lw=0.8))
        ax.text(x, y, text, ha="center", va="center", fontsize=6.5 if kind == "more" else 8)
    belief = ", ".join(f"{s} {p:g}" for s, p in tree.initial_belief.items())
    if belief:
        ax.text(-0.75, -0.6, f"initial belief: {belief}", fontsize=7, color="#555555")
    return fig


__all__ = ["MAX_DEPTH", "draw_tree", "tree_figure", "tree_path"]
