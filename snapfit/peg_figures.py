"""The figures of docs/peg_in_hole.md, remade from the scene by one command each.

``python -m snapfit.peg_figures states``: every contact state S0..S22, the peg posed in it
(:mod:`sim.peg_poses`), drawn as a y-z section of the scene's own geoms, with MuJoCo's
contact points, each panel titled with the state the ground truth recognised there.

``python -m snapfit.peg_figures concept --seeds 100 --workers 2``: the measured initial
concept, where Downward from S0 (``tasks/peg_downward.task``) leaves the peg over that
many seeds, at the tick it stops and after the task's 0.5 s rest, as a bar chart, and the
table printed in markdown.

``python -m snapfit.peg_figures scene``: an offscreen MuJoCo rendering of the arm and the
part (needs an OpenGL context: ``MUJOCO_GL=egl`` on a headless machine).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from sim import PEG_CONTACT_STATES, PegSceneParams
from sim.peg_poses import Pose, PosingModel, state_poses
from sim.peg_scene import PART_TOP_NOMINAL_M, PEG_LENGTH_M
from snapfit.subcommand import parse_workers

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
_MM = 1e3


def _part_sections(pm: PosingModel) -> list[np.ndarray]:
    """Each part box cut by the plane x = 0, as a polygon (N, 2) in hole-frame mm (y, z).

    Read from the compiled posing model (positions, sizes, orientations of its geoms), so
    the picture is the scene's geometry, not a second drawing of it."""
    m, d = pm.sim.model, pm.sim.data
    origin = np.array(PART_TOP_NOMINAL_M)
    polys = []
    for name in pm.part_geoms:
        g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, name)
        centre, rot, half = d.geom_xpos[g] - origin, d.geom_xmat[g].reshape(3, 3), m.geom_size[g]
        if abs(centre[0]) > half[0] + 1e-9 and abs(rot[0, 0]) > 0.999:
            continue  # the slot's end blocks lie off the section plane
        corners = [centre + rot @ (0.0, sy * half[1], sz * half[2])
                   for sy, sz in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
        polys.append(np.array([(c[1] * _MM, c[2] * _MM) for c in corners]))
    return polys


def _peg_outline(pose: Pose, radius_m: float) -> np.ndarray:
    c, s = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    pts = []
    for y, z in ((-radius_m, 0.0), (radius_m, 0.0), (radius_m, PEG_LENGTH_M),
                 (-radius_m, PEG_LENGTH_M)):
        pts.append(((pose.y_m + c * y - s * z) * _MM, (pose.z_m + s * y + c * z) * _MM))
    return np.array(pts)


def draw_states(out: Path, params: PegSceneParams | None = None) -> Path:
    """The contact-state sheet: one panel per state."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    pm = PosingModel(params or PegSceneParams())
    poses = state_poses(pm)
    parts = _part_sections(pm)
    cols = 6
    rows = math.ceil(len(poses) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.5 * rows))
    for ax in axes.flat:
        ax.set_axis_off()
    for ax, pose in zip(axes.flat, poses.values(), strict=False):
        snap = pm.place(pose)
        for poly in parts:
            ax.add_patch(Polygon(poly, closed=True, fc="0.7", ec="none"))
        ax.add_patch(Polygon(_peg_outline(pose, pm.params.peg_diameter_m / 2), closed=True,
                             fc=(0.85, 0.45, 0.2, 0.85), ec="k", lw=0.6))
        for c in snap.contacts:
            ax.plot(c.hole_yz_m[0] * _MM, c.hole_yz_m[1] * _MM, "o", ms=4, mfc="red", mec="k",
                    mew=0.4)
        ax.set_xlim(-18, 18)
        ax.set_ylim(-11.5, 6.5)
        ax.set_aspect("equal")
        pairs = ", ".join(f"{a}-{b}" for a, b in sorted(snap.pairs)) or "no contact"
        ax.set_title(f"{snap.state.id} {snap.state.name}\n{pairs}", fontsize=8)
    fig.suptitle("Contact states of the 2D peg-in-hole (y-z section at x = 0, mm; red: "
                 "MuJoCo contact points; each title is the state the ground truth recognised)",
                 fontsize=10)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return out


def draw_concept(results: dict[str, dict[str, Any]], out: Path) -> Path:
    """The measured initial concept as grouped bars, one group per state (table order), one
    bar per survey (``results``: a label -> a :func:`snapfit.peg_survey.survey` result)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = {s.id: s.name for s in PEG_CONTACT_STATES}
    order = {s.id: i for i, s in enumerate(PEG_CONTACT_STATES)}
    ids = sorted({r["state"] for res in results.values() for r in res["end_states"]},
                 key=lambda i: order.get(i, 99))
    fig, ax = plt.subplots(figsize=(9, 4))
    width = 0.8 / len(results)
    for k, (label, res) in enumerate(results.items()):
        share = {r["state"]: r["share"] for r in res["end_states"]}
        xs = [i + (k - (len(results) - 1) / 2) * width for i in range(len(ids))]
        ax.bar(xs, [100 * share.get(i, 0.0) for i in ids], width, ec="k",
               label=f"{label} ({res['runs']} seeds)")
    ax.set_xticks(range(len(ids)), [f"{i} {names.get(i, i)}" for i in ids])
    ax.tick_params(axis="x", labelsize=8, labelrotation=35)
    for tick in ax.get_xticklabels():
        tick.set_horizontalalignment("right")
    ax.set_ylabel("runs [%]")
    ax.set_title("Downward from S0: the contact state it leaves, measured", fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out


def concept_table(results: dict[str, dict[str, Any]]) -> str:
    """A markdown table: one row per state, one column of runs (and share) per survey."""
    order = {s.id: i for i, s in enumerate(PEG_CONTACT_STATES)}
    names = {s.id: s.name for s in PEG_CONTACT_STATES}
    ids = sorted({r["state"] for res in results.values() for r in res["end_states"]},
                 key=lambda i: order.get(i, 99))
    lines = ["| state | name | " + " | ".join(results) + " |",
             "| --- | --- | " + " | ".join("---" for _ in results) + " |"]
    for i in ids:
        cells = []
        for res in results.values():
            row = next((r for r in res["end_states"] if r["state"] == i), None)
            cells.append(f"{row['runs']} ({row['share']:.0%})" if row else "-")
        lines.append(f"| {i} | {names.get(i, i)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def render_scene(out: Path) -> Path:
    """An offscreen rendering of the arm at S0's height over the part."""
    import matplotlib.pyplot as plt

    from sim import PEG_HOME_Q, build_peg_model

    model = build_peg_model(PegSceneParams())
    data = mujoco.MjData(model)
    data.qpos[:6] = PEG_HOME_Q
    mujoco.mj_forward(model, data)
    cam = mujoco.MjvCamera()
    cam.lookat[:] = np.add(PART_TOP_NOMINAL_M, (0.0, 0.0, 0.04))
    cam.distance, cam.azimuth, cam.elevation = 0.35, 150.0, -15.0
    with mujoco.Renderer(model, 480, 640) as renderer:
        renderer.update_scene(data, cam)
        image = renderer.render()
    plt.imsave(out, image)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m snapfit.peg_figures", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("figure", choices=("states", "concept", "scene"))
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--workers", type=parse_workers, default=2)
    ap.add_argument("--out", type=Path, default=None, help="the PNG (default: under docs/)")
    args = ap.parse_args(argv)
    if args.figure == "states":
        print(draw_states(args.out or DOCS / "peg_states.png"))
    elif args.figure == "scene":
        try:
            print(render_scene(args.out or DOCS / "peg_scene.png"))
        except Exception as e:
            print(f"cannot render offscreen ({type(e).__name__}: {e}); on a headless machine "
                  "set MUJOCO_GL=egl (or osmesa)", file=sys.stderr)
            return 2
    else:
        from snapfit.peg_survey import survey, text

        task, seeds = ROOT / "tasks" / "peg_downward.task", list(range(args.seeds))
        results = {"at Downward's stop": survey(task, seeds, args.workers, at="rest"),
                   "after 0.5 s at rest": survey(task, seeds, args.workers)}
        for res in results.values():
            print(text(res))
            print()
        print(concept_table(results))
        print(draw_concept(results, args.out or DOCS / "peg_initial_concept.png"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
