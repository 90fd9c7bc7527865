"""What ``learn observation`` shows: the transition table (initial state -> next states ->
cluster, as text and as a picture) and the scatter plots of each element's clusters."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from dsl.contact_states import state_key
from dsl.observation_model import ObservationModel
from learn.goal_check import FOLDS
from learn.observation import ElementFit
from learn.tree_design import Node


def transition_table_text(model: ObservationModel) -> str:
    """Per element: its features, then one line per transition with its trials, the cluster
    most of them fell in and the left-out predictions."""
    lines = []
    for name, e in model.elements.items():
        lines.append(f"{name}: features {e.features[0].name}, {e.features[1].name} "
                     f"(Fisher J {max(e.feature_scores.values()):.3g}); {len(e.clusters)} "
                     f"clusters, distinction rate {e.distinction_rate:.3f}, LOOCV accuracy "
                     f"{e.loocv_accuracy:.3f}")
        width = max(len(r.initial_state) for r in e.transitions)
        for r in e.transitions:
            predicted = ", ".join(f"{lab} {n}" for lab, n in r.label_counts.items())
            lines.append(f"  {r.initial_state:<{width}} -> {r.next_state:<5} "
                         f"{r.trials:>4} trials  cluster {r.majority_label:<4} "
                         f"(left out: {predicted})")
        lines.append("  LOOCV confusion (row: cluster, column: predicted): "
                     + "   ".join(f"{lab} [{' '.join(str(n) for n in row)}]"
                                  for lab, row in zip(e.confusion_labels, e.confusion,
                                                      strict=True)))
    g = model.goal_check
    if g is not None:
        lines.append(f"goal test ({model.goal} sensed from the last sample of "
                     f"{', '.join(g.channels)}, and their magnitudes), on {g.trials} "
                     f"trials ({g.goal_trials} in the goal): {g.false_in} false in, "
                     f"{g.false_out} false out; in 10-fold cross-validation "
                     f"{g.cv_false_in} false in, {g.cv_false_out} false out")
    else:
        lines.append(f"no goal test: it is fitted from at least {2 * FOLDS} finished trials "
                     f"with {FOLDS} or more in {model.goal} and {FOLDS} or more not, which "
                     f"these trials do not hold (prepare more: --per-pair); a tree's run "
                     f"then ends in success at a success leaf, unconfirmed")
    return "\n".join(lines)


def summary(model: ObservationModel) -> dict[str, Any]:
    """The figures of every element, for ``--json``."""
    return {"elements": {name: {
        "features": [f.name for f in e.features], "criterion": e.criterion,
        "feature_score": max(e.feature_scores.values()),
        "clusters": len(e.clusters), "distinction_rate": e.distinction_rate,
        "loocv_accuracy": round(e.loocv_accuracy, 6),
        "confusion": {"labels": list(e.confusion_labels),
                      "matrix": [list(r) for r in e.confusion]},
        "transitions": [{"initial_state": r.initial_state, "next_state": r.next_state,
                         "trials": r.trials, "cluster": r.majority_label}
                        for r in e.transitions]}
        for name, e in model.elements.items()},
        "initial_belief": model.initial_belief, "goal": model.goal,
        "goal_check": None if model.goal_check is None else {
            k: getattr(model.goal_check, k)
            for k in ("channels", "trials", "goal_trials", "false_in", "false_out",
                      "cv_false_in", "cv_false_out")}}


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_transition_table(model: ObservationModel, path: Path) -> None:
    """One panel per element: initial states (left) -> next states (middle) -> clusters
    (right), a line per transition, its width the trial count."""
    plt = _pyplot()
    names = list(model.elements)
    tallest = max(max(len(e.clusters), len({r.initial_state for r in e.transitions}))
                  for e in model.elements.values())
    fig, axes = plt.subplots(1, len(names), figsize=(3.6 * len(names), max(4.2, 0.3 * tallest)),
                             squeeze=False)
    for ax, name in zip(axes[0], names, strict=True):
        e = model.elements[name]
        cols = [sorted({r.initial_state for r in e.transitions}, key=state_key),
                sorted({r.next_state for r in e.transitions}, key=state_key),
                list(e.confusion_labels)]
        ys = [{s: 1.0 - (k + 0.5) / len(col) for k, s in enumerate(col)} for col in cols]
        most = max(r.trials for r in e.transitions)
        for r in e.transitions:
            w = 0.5 + 3.0 * r.trials / most
            ax.plot([0, 1], [ys[0][r.initial_state], ys[1][r.next_state]], "-", lw=w,
                    color="tab:blue", alpha=0.6)
            ax.plot([1, 2], [ys[1][r.next_state], ys[2][r.majority_label]], "-", lw=w,
                    color="tab:orange", alpha=0.6)
        for x, col in enumerate(ys):
            for s, y in col.items():
                ax.text(x, y, s, ha="center", va="center", fontsize=9,
                        bbox={"boxstyle": "round", "fc": "white", "ec": "0.5"})
        ax.set_xlim(-0.4, 2.4)
        ax.set_ylim(0, 1)
        ax.set_xticks([0, 1, 2], ["initial", "next", "cluster"])
        ax.set_yticks([])
        ax.set_title(f"{name} (LOOCV {100 * e.loocv_accuracy:.0f} %)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_clusters(fits: list[ElementFit], path: Path) -> None:
    """One panel per element: its trials in the two standardised features, coloured by
    cluster, with each cluster's 2-sigma ellipse and the next state it mostly means."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(fits), figsize=(4.2 * len(fits), 4.0), squeeze=False)
    colours = plt.get_cmap("tab10")
    for ax, f in zip(axes[0], fits, strict=True):
        e = f.observation
        for k, c in enumerate(e.clusters):
            mine = [lab == c.label for lab in f.cluster]
            pts = f.z[mine]
            others = len({t[1] for t, m in zip(f.transition, mine, strict=True) if m}) - 1
            more = f" +{others} more" if others else ""
            ax.scatter(pts[:, 0], pts[:, 1], s=12, color=colours(k % 10),
                       label=f"{c.label}: {c.majority_next_state}{more}")
            vals, vecs = np.linalg.eigh(np.asarray(c.cov))
            t = np.linspace(0, 2 * np.pi, 100)
            ring = (vecs @ (2.0 * np.sqrt(np.maximum(vals, 0))[:, None]
                            * np.vstack([np.cos(t), np.sin(t)]))).T + np.asarray(c.mean)
            ax.plot(ring[:, 0], ring[:, 1], "-", lw=0.8, color=colours(k % 10))
        ax.set_xlabel(f"{e.features[0].name} (standardised)")
        ax.set_ylabel(f"{e.features[1].name} (standardised)")
        ax.set_title(f.name, fontsize=10)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_tree(root: Node, path: Path) -> None:
    """The designed tree, root left: elements in boxes, leaves green (success) or red
    (failure), each edge with its label and its probability given the node was reached."""
    plt = _pyplot()
    placed: list[tuple[float, float, Node]] = []
    edges: list[tuple[float, float, float, float, str]] = []
    next_leaf = [0.0]

    def place(node: Node, depth: int) -> float:
        if node.element is None or not node.branches:
            y = next_leaf[0]
            next_leaf[0] += 1.0
        else:
            kids = [(lab, p, place(child, depth + 1))
                    for lab, (p, child) in node.branches.items()]
            y = sum(yc for _, _, yc in kids) / len(kids)
            edges.extend((depth, -y, depth + 1, -yc, f"{lab} {p:.2f}") for lab, p, yc in kids)
        placed.append((depth, -y, node))
        return y

    place(root, 0)
    depth = max(x for x, _, _ in placed)
    fig, ax = plt.subplots(figsize=(2.2 + 2.0 * depth, 1.0 + 0.45 * next_leaf[0]))
    for x0, y0, x1, y1, text in edges:
        ax.plot([x0, x1], [y0, y1], "-", color="0.6", lw=0.8)
        ax.text(x0 + 0.55 * (x1 - x0), y0 + 0.55 * (y1 - y0), text, fontsize=7,
                ha="center", va="bottom", color="0.3")
    for x, y, node in placed:
        colour = {"success": "#c8f0c8", "failure": "#f5c6c6"}.get(str(node.result), "white")
        ax.text(x, y, node.element or str(node.result), ha="center", va="center", fontsize=8,
                bbox={"boxstyle": "round", "fc": colour, "ec": "0.4"})
    ax.set_xlim(-0.5, depth + 0.5)
    ax.set_ylim(-next_leaf[0], 1.0)
    ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
