"""The PNG of a run: the state sequence over forces, torques and outputs ([CBT] figure 14).

One frame convention throughout: every curve is along the task's outputs, the frame the
conditions read (``Fy`` in ``until Fy > 3 N`` is the force along output ``y``), and the
thresholds the conditions compare a signal with are drawn over the states they belong to
(dashed; red for a ``fail_if``), so a plot shows why each state ended.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from dsl.expression_tree import BoolOp, Call, Compare, Expr, Name, Neg, Not, Num
from dsl.model import Task
from runtime.trace import Trace


def thresholds(task: Task) -> dict[str, list[tuple[str, float, bool]]]:
    """Per state: (signal, bound [SI], is a fail_if) of every ``SIGNAL op NUMBER`` (and
    ``travel(OUT) op NUMBER``, as ``"travel(OUT)"``)."""

    def signal(e: Expr) -> str | None:
        if isinstance(e, Name):
            return e.id
        if isinstance(e, Call) and e.fn == "travel" and e.args and isinstance(e.args[0], Name):
            return f"travel({e.args[0].id})"  # drawn from the output's value at entry
        return None

    def number(e: Expr) -> float | None:
        if isinstance(e, Num):
            return e.value_si
        if isinstance(e, Neg) and isinstance(e.operand, Num):  # -25 mm
            return -e.operand.value_si
        return None

    def walk(e: Expr) -> list[tuple[str, float]]:
        if isinstance(e, Compare):
            for a, b in ((e.left, e.right), (e.right, e.left)):
                name, value = signal(a), number(b)
                if name is not None and value is not None:
                    return [(name, value)]
            return []
        if isinstance(e, BoolOp):
            return [x for op in e.operands for x in walk(op)]
        if isinstance(e, Not):
            return walk(e.operand)
        return []

    out: dict[str, list[tuple[str, float, bool]]] = {}
    for name, st in task.states.items():
        found = [(s, v, False) for tr in st.transitions for s, v in walk(tr.condition)]
        found += [(s, v, True) for c in st.fail_if for s, v in walk(c)]
        out[name] = found
    return out


def plot_run(trace: Trace, path: Path, title: str, task: Task | None = None) -> Path:
    """Forces and moments along the outputs, the outputs themselves (mm, deg), states as
    shaded bands; with ``task``, each state's thresholds over its band."""
    t = trace.column("time_s")
    state = trace.column("state").astype(int)
    fy = trace.group("f_y")
    y = trace.group("y")
    names = [c.removeprefix("f_") for c in trace.columns[trace.slices["f_y"]]]
    outs = [c.removeprefix("y_") for c in trace.columns[trace.slices["y"]]]
    fig, (ax_f, ax_m, ax_y) = plt.subplots(3, 1, sharex=True, figsize=(11, 8.5))
    ax_a = ax_y.twinx()
    colour: dict[str, str] = {}
    for j, n in enumerate(names):
        ax = ax_m if n.startswith("M") else ax_f
        (line,) = ax.plot(t, fy[:, j], lw=0.9, label=n)
        colour[n] = line.get_color()
    for j, o in enumerate(outs):
        angle = names[j].startswith("M")
        ax = ax_a if angle else ax_y
        (line,) = ax.plot(t, np.degrees(y[:, j]) if angle else y[:, j] * 1000.0, lw=0.9,
                          ls="--" if angle else "-", label=f"{o} [{'deg' if angle else 'mm'}]",
                          color=f"C{j if j < 3 else j + 3}")  # C3 is red: the fail_if's
        colour[o] = line.get_color()
    edges = np.flatnonzero(np.diff(state)) + 1
    starts = np.concatenate([[0], edges])
    ends = np.concatenate([edges, [len(t) - 1]])
    bounds = thresholds(task) if task is not None else {}
    for k, (a, b) in enumerate(zip(starts, ends, strict=True)):
        shade = "#f2f2f2" if k % 2 else "#ffffff"
        for ax in (ax_f, ax_m, ax_y):
            ax.axvspan(t[a], t[b], color=shade, zorder=0)
            ax.axvline(t[a], color="#999999", lw=0.5, zorder=1)
        sname = trace.state_names[state[a]]
        ax_f.text(t[a], 1.01, sname, rotation=45, fontsize=7,
                  transform=ax_f.get_xaxis_transform(), va="bottom", ha="left")
        for signal, bound, guard in bounds.get(sname, []):
            if signal.startswith("travel("):  # a travel bound: from where the state began
                signal = signal[len("travel("):-1]
                if signal not in outs:
                    continue
                bound += float(y[a, outs.index(signal)])
            _bound(signal, bound, guard, t[a], t[b], names, outs, colour,
                   (ax_f, ax_m, ax_y, ax_a))
    ax_f.set_ylabel("force along output [N]")
    ax_m.set_ylabel("moment along output [N m]")
    ax_y.set_ylabel("position [mm]")
    ax_a.set_ylabel("angle [deg] (dashed)")
    ax_y.set_xlabel("time [s]")
    for ax in (ax_f, ax_m):
        ax.legend(loc="upper left", fontsize=8)
    h1, l1 = ax_y.get_legend_handles_labels()
    h2, l2 = ax_a.get_legend_handles_labels()
    ax_y.legend(h1 + h2, l1 + l2, loc="upper left", fontsize=7, ncol=2)
    fig.suptitle(f"{title}\nforces, moments and outputs along the task's outputs (the frame "
                 f"the conditions read); dashed: the thresholds of each state's conditions, "
                 f"red: fail_if", y=0.995, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _bound(signal: str, bound: float, guard: bool, t0: float, t1: float, names: list[str],
           outs: list[str], colour: dict[str, str], axes: tuple[object, ...]) -> None:
    """One threshold as a dashed segment over its state's band, on the signal's axes."""
    ax_f, ax_m, ax_y, ax_a = axes
    if signal in names:
        ax = ax_m if signal.startswith("M") else ax_f
        value = bound
    elif signal in outs:
        angle = names[outs.index(signal)].startswith("M")
        ax, value = (ax_a, math.degrees(bound)) if angle else (ax_y, bound * 1000.0)
    else:
        return  # time, time_in_state: the band's own length shows them
    ax.hlines(value, t0, t1, colors="#c62828" if guard else colour.get(signal, "k"),  # type: ignore[attr-defined]
              linestyles="dashed", lw=1.0, zorder=3)
