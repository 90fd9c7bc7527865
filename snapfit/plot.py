"""The PNG of a run: the state sequence over forces and torques (like [CBT] figure 14)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from runtime.trace import Trace


def plot_run(trace: Trace, path: Path, title: str) -> Path:
    """Forces (top) and torques along the angle outputs (bottom), states as shaded bands."""
    t = trace.column("time_s")
    state = trace.column("state").astype(int)
    w = trace.group("wrench")
    fy = trace.group("f_y")
    names = [c.removeprefix("f_") for c in trace.columns[trace.slices["f_y"]]]
    fig, (ax_f, ax_m) = plt.subplots(2, 1, sharex=True, figsize=(11, 6.5))
    for i, lbl in enumerate(("Fx", "Fy", "Fz")):
        ax_f.plot(t, w[:, i], lw=0.9, label=f"{lbl} (world)")
    for j, n in enumerate(names):
        if n.startswith("M"):
            ax_m.plot(t, fy[:, j], lw=0.9, label=n)
    edges = np.flatnonzero(np.diff(state)) + 1
    starts = np.concatenate([[0], edges])
    ends = np.concatenate([edges, [len(t) - 1]])
    for k, (a, b) in enumerate(zip(starts, ends, strict=True)):
        shade = "#f2f2f2" if k % 2 else "#ffffff"
        for ax in (ax_f, ax_m):
            ax.axvspan(t[a], t[b], color=shade, zorder=0)
            ax.axvline(t[a], color="#999999", lw=0.5, zorder=1)
        ax_f.text(t[a], 1.01, trace.state_names[state[a]], rotation=45, fontsize=7,
                  transform=ax_f.get_xaxis_transform(), va="bottom", ha="left")
    ax_f.set_ylabel("force [N]")
    ax_m.set_ylabel("moment along output [N m]")
    ax_m.set_xlabel("time [s]")
    ax_f.legend(loc="upper left", fontsize=8)
    ax_m.legend(loc="upper left", fontsize=8)
    fig.suptitle(title, y=0.995, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
