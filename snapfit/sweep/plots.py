"""The PNG plots of a sweep's report (matplotlib, headless), one per question asked of it."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np


def _figure(width_in: float = 6.0, height_in: float = 3.2) -> tuple[Any, Any]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt.subplots(figsize=(width_in, height_in), dpi=100)


def _save(fig: Any, path: Path) -> Path:
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def plot_success(report: dict[str, Any], path: Path) -> Path:
    """Success rate with its 95 % Wilson interval, beside the truth's and the agreement's."""
    fig, ax = _figure(5.0, 3.0)
    n = max(report["runs"], 1)
    lo, hi = report["success_ci95"]
    rate = report["success"] / n
    bars = {"verdict: success": rate, "truth: assembled": report["truth_assembled"] / n,
            "verdict agrees": report["verdict_agrees_with_truth"] / n}
    ax.bar(list(bars), list(bars.values()), color=["tab:blue", "tab:green", "tab:gray"])
    ax.errorbar([0], [rate], yerr=[[rate - lo], [hi - rate]], color="black", capsize=6,
                label="95 % Wilson interval")
    ax.set_ylim(0, 1.05)
    ax.set_ylabel(f"fraction of {report['runs']} runs")
    ax.legend(loc="lower right")
    return _save(fig, path)


def plot_confusion(report: dict[str, Any], path: Path) -> Path:
    """The verdict-versus-truth confusion matrix, counts in the cells."""
    fig, ax = _figure(4.2, 3.4)
    c = report["confusion"]
    m = np.array([[c["success"]["assembled"], c["success"]["not_assembled"]],
                  [c["failure"]["assembled"], c["failure"]["not_assembled"]]])
    ax.imshow(m, cmap="Blues", vmin=0, vmax=max(int(m.max()), 1))
    for (i, j), v in np.ndenumerate(m):
        ax.text(j, i, str(v), ha="center", va="center", fontsize=14,
                color="white" if v > m.max() / 2 else "black")
    ax.set_xticks([0, 1], ["assembled", "not assembled"])
    ax.set_yticks([0, 1], ["success", "failure"])
    ax.set_xlabel("truth (goal reached)")
    ax.set_ylabel("verdict")
    return _save(fig, path)


def plot_cycle_times(report: dict[str, Any], path: Path) -> Path:
    """Histogram of the successful runs' cycle times with the median and the p95."""
    fig, ax = _figure()
    cycles = [r["cycle_time_s"] for r in report["rows"] if r["success"]]
    if cycles:
        ax.hist(cycles, bins=min(30, max(5, len(cycles) // 3)), color="tab:blue")
        for key, style in (("cycle_time_s_median", "-"), ("cycle_time_s_p95", "--")):
            ax.axvline(report[key], color="black", linestyle=style,
                       label=f"{key.removeprefix('cycle_time_s_')} {report[key]:.2f} s")
        ax.legend()
    ax.set_xlabel("cycle time of a successful run [s]")
    ax.set_ylabel("runs")
    return _save(fig, path)


def plot_forces(report: dict[str, Any], path: Path) -> Path:
    """Per run: peak filtered wrist force (what the runtime saw) against the peak true
    contact force (what the parts felt)."""
    fig, ax = _figure(4.6, 4.0)
    rows = [r for r in report["rows"] if r["peak_contact_force_n"] is not None]
    for ok, colour, label in ((True, "tab:blue", "success"), (False, "tab:red", "failure")):
        pick = [r for r in rows if r["success"] is ok]
        if pick:
            ax.scatter([r["peak_force_n"] for r in pick],
                       [r["peak_contact_force_n"] for r in pick], s=14, color=colour,
                       label=label)
    top = max([1.0] + [max(r["peak_force_n"], r["peak_contact_force_n"]) for r in rows])
    ax.plot([0, top], [0, top], color="gray", linewidth=0.8, label="equal")
    ax.set_xlabel("peak filtered wrist force [N]")
    ax.set_ylabel("peak true net contact force on the tool [N]")
    ax.legend()
    return _save(fig, path)


def plot_state_times(report: dict[str, Any], path: Path) -> Path:
    """Mean time per state over the runs that entered it."""
    means = report["state_time_s_mean"]
    fig, ax = _figure(6.0, 0.6 + 0.25 * max(len(means), 1))
    names = list(means)
    ax.barh(names, [means[k] for k in names], color="tab:blue")
    ax.invert_yaxis()
    ax.set_xlabel("mean time in state [s]")
    return _save(fig, path)


def plot_failures(report: dict[str, Any], path: Path) -> Path:
    """Failed runs counted by what ended them."""
    reasons = report["failure_reasons"]
    fig, ax = _figure(7.0, 0.8 + 0.3 * max(len(reasons), 1))
    if reasons:
        labels = [k if len(k) <= 70 else k[:67] + "..." for k in reasons]
        ax.barh(labels, list(reasons.values()), color="tab:red")
        ax.invert_yaxis()
    else:
        ax.text(0.5, 0.5, "no failed run", ha="center", va="center", transform=ax.transAxes)
        ax.set_yticks([])
    ax.set_xlabel("failed runs")
    return _save(fig, path)


PLOTS = {
    "success.png": plot_success,
    "confusion.png": plot_confusion,
    "cycle_time.png": plot_cycle_times,
    "forces.png": plot_forces,
    "state_times.png": plot_state_times,
    "failures.png": plot_failures,
}
"""File name -> the function that draws it."""


def write_plots(report: dict[str, Any], folder: Path) -> list[Path]:
    """Every plot of :data:`PLOTS` into ``folder``."""
    return [draw(report, folder / name) for name, draw in PLOTS.items()]
