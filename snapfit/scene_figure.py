"""The e-stop scene drawn with its dimensions, from the scene model: ``docs/estop_scene.png``.

``python -m snapfit.scene_figure [--out docs/estop_scene.png]`` remakes the drawing (it
refuses to overwrite unless ``--force``) and prints the dimension table and the start
pose's geometry (:func:`start_pose_geometry`) that ``docs/estop_scene.md`` quotes. Every
number comes from :mod:`sim.estop_scene` through :mod:`sim.estop_dimensions`.

Left: the top of the box around slot 3 (x along the row of slots, y across), with the
switch's footprint at the tutorial's start pose and where the opening may really be
(the box's +-3 mm uncertainty in x and y). Right: a section across slot 3 (y-z at the
slot's centre) with the switch seated and latched.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sim import estop_scene as s
from sim.estop_dimensions import (
    clearance_x_m,
    dimensions_markdown,
    guide_inner_x_m,
    guide_inner_y_m,
)

START_X_M, START_Y_M, START_TILT_DEG = 0.0055, 0.0185, 12.0
"""The tutorial's approach pose: switch bottom centre at x, y [m]; theta = psi [deg]."""
BOX_UNCERTAINTY_M = 0.003
"""The shipped task's box_x and box_y: uniform +-3 mm."""
DEFAULT_OUT = Path("docs") / "estop_scene.png"


def _rot_x(a: float) -> np.ndarray:
    c, sn = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -sn], [0, sn, c]])


def _rot_y(a: float) -> np.ndarray:
    c, sn = math.cos(a), math.sin(a)
    return np.array([[c, 0, sn], [0, 1, 0], [-sn, 0, c]])


def _rot_z(a: float) -> np.ndarray:
    c, sn = math.cos(a), math.sin(a)
    return np.array([[c, -sn, 0], [sn, c, 0], [0, 0, 1]])


def bottom_corners_m(x_m: float, y_m: float, theta_deg: float, psi_deg: float,
                     phi_deg: float = 0.0) -> np.ndarray:
    """The switch's four bottom corners in the slot frame [m], shape (4, 3), tip at z = 0.

    The chain of the shipped task: tool pointing down (``rpy(180 deg, 0, 0)``), then ZYX
    angles phi, theta, psi; the corners are (+-x/2, +-y/2, 0) in the tip frame f2.
    """
    r = _rot_x(math.pi) @ _rot_z(math.radians(phi_deg)) @ _rot_y(math.radians(theta_deg)) \
        @ _rot_x(math.radians(psi_deg))
    hx, hy = s.SWITCH_SIZE_X_M / 2, s.SWITCH_SIZE_Y_M / 2
    corners = np.array([[sx * hx, sy * hy, 0.0] for sx in (-1, 1) for sy in (-1, 1)])
    return np.array([x_m, y_m, 0.0]) + corners @ r.T


@dataclass(frozen=True)
class StartGeometry:
    """Where the start pose puts the switch's lowest corner, and its margins [m]."""

    corner: np.ndarray
    """The lowest bottom corner (x, y, z below the tip) in the slot frame [m]."""
    drop_y_m: float
    """How much higher the corner next to it along y hangs (the -y/+y neighbour) [m]."""
    drop_x_m: float
    """How much higher the corner next to it along x hangs [m]."""
    flat_top_y_m: float
    """Where the box top's flat surface begins beyond the opening's +y edge [m]."""
    margin_y_m: float
    """Corner y minus (flat top + the box's worst y offset) [m]: lands on the top if > 0."""
    margin_x_m: float
    """Corner x minus (the opening's -x edge + the box's worst x offset) [m]: inside if > 0."""
    travel_x_m: float
    """Corner x to the opening's -x edge, nominal [m]: what the x search travels."""


def start_pose_geometry() -> StartGeometry:
    """The start pose's lowest corner and its margins against the box's uncertainty."""
    c = bottom_corners_m(START_X_M, START_Y_M, START_TILT_DEG, START_TILT_DEG)
    order = np.argsort(c[:, 2])
    low = c[order[0]]
    others = c[order[1:]]
    same_x = [p for p in others if abs(p[0] - low[0]) < s.SWITCH_SIZE_X_M / 2]
    same_y = [p for p in others if abs(p[1] - low[1]) < s.SWITCH_SIZE_Y_M / 2]
    flat = s.SLOT_OPENING_Y_M / 2 + s.SLOT_CHAMFER_M
    edge_x = -s.SLOT_OPENING_X_M / 2
    return StartGeometry(
        corner=low, drop_y_m=float(same_x[0][2] - low[2]), drop_x_m=float(same_y[0][2] - low[2]),
        flat_top_y_m=flat, margin_y_m=float(low[1] - flat - BOX_UNCERTAINTY_M),
        margin_x_m=float(low[0] - edge_x - BOX_UNCERTAINTY_M), travel_x_m=float(low[0] - edge_x))


def start_pose_text() -> str:
    """The start pose's geometry in millimetres, as ``docs/estop_scene.md`` quotes it."""
    g = start_pose_geometry()
    mm = 1000.0
    return "\n".join([
        f"lowest corner at x {g.corner[0] * mm:.2f} mm, y {g.corner[1] * mm:.2f} mm, "
        f"{-g.corner[2] * mm:.2f} mm below the tip",
        f"its neighbour along y hangs {g.drop_y_m * mm:.2f} mm higher, along x "
        f"{g.drop_x_m * mm:.2f} mm higher",
        f"flat top from y {g.flat_top_y_m * mm:.2f} mm; corner margin with the box 3 mm "
        f"towards +y: {g.margin_y_m * mm:.2f} mm",
        f"opening's -x edge {s.SLOT_OPENING_X_M / 2 * mm:.2f} mm from the centre; corner "
        f"inside it by {g.travel_x_m * mm:.2f} mm nominal, {g.margin_x_m * mm:.2f} mm with "
        f"the box 3 mm towards +x",
    ])


def _dim(ax: object, p0: tuple[float, float], p1: tuple[float, float], text: str,
         offset: tuple[float, float] = (0.0, 0.0)) -> None:
    """A dimension line with arrows at both ends and its text beside the middle [mm]."""
    a = ax  # matplotlib Axes; typed loosely so that the module imports without matplotlib
    a.annotate("", xy=p1, xytext=p0,  # type: ignore[attr-defined]
               arrowprops={"arrowstyle": "<->", "lw": 0.8, "color": "k"})
    mid = ((p0[0] + p1[0]) / 2 + offset[0], (p0[1] + p1[1]) / 2 + offset[1])
    a.text(*mid, text, ha="center", va="center", fontsize=7,  # type: ignore[attr-defined]
           bbox={"fc": "white", "ec": "none", "pad": 0.5})


def draw(path: Path) -> Path:
    """Draw the figure into ``path`` (PNG) and return it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon, Rectangle

    mm = 1000.0
    fig, (top, sec) = plt.subplots(1, 2, figsize=(13, 5.4), dpi=120,
                                   gridspec_kw={"width_ratios": [1.45, 1]})
    # --- top view, slot 3 at the origin ---------------------------------------------------
    ax_, ay_ = s.SLOT_OPENING_X_M / 2 * mm, s.SLOT_OPENING_Y_M / 2 * mm
    kx, ky = s.KEYWAY_HALF_WIDTH_M * mm, (s.SLOT_OPENING_Y_M / 2 + s.KEYWAY_DEPTH_M) * mm
    c = s.SLOT_CHAMFER_M * mm
    hy = s.BOX_HALF_Y_M * mm
    top.add_patch(Rectangle((-52, -hy), 104, 2 * hy, fc="#f2e28a", ec="k", lw=0.8))
    opening = [(-ax_, -ay_), (ax_, -ay_), (ax_, ay_), (kx, ay_), (kx, ky), (-kx, ky),
               (-kx, ay_), (-ax_, ay_)]
    top.add_patch(Polygon(opening, fc="white", ec="k", lw=1.0))
    top.add_patch(Rectangle((-ax_ - c, -ay_ - c), 2 * (ax_ + c), 2 * (ay_ + c), fill=False,
                            ec="0.5", lw=0.6, ls=":"))
    u = BOX_UNCERTAINTY_M * mm
    top.add_patch(Rectangle((-ax_ - u, -ay_ - u), 2 * (ax_ + u), 2 * (ay_ + u), fill=False,
                            ec="tab:blue", lw=0.8, ls="--"))
    pitch = s.SLOT_PITCH_M * mm
    for dx in (-pitch, pitch):  # the neighbouring slots, cut by the frame
        top.add_patch(Rectangle((dx - ax_, -ay_), 2 * ax_, 2 * ay_, fc="white", ec="k", lw=0.6))
    sw = s.SWITCH_SIZE_X_M / 2 * mm, s.SWITCH_SIZE_Y_M / 2 * mm
    top.add_patch(Rectangle((-sw[0], -sw[1]), 2 * sw[0], 2 * sw[1], fill=False, ec="tab:red",
                            lw=0.8, ls="--"))
    corners = bottom_corners_m(START_X_M, START_Y_M, START_TILT_DEG, START_TILT_DEG) * mm
    ring = corners[[0, 1, 3, 2]]
    top.add_patch(Polygon(ring[:, :2], fc="#e8a0a0", ec="tab:red", lw=1.0, alpha=0.8))
    g = start_pose_geometry()
    top.plot(g.corner[0] * mm, g.corner[1] * mm, "o", color="darkred", ms=4)
    top.plot(START_X_M * mm, START_Y_M * mm, "+", color="k", ms=8)
    top.annotate(f"start: tip at x {START_X_M * mm:g}, y {START_Y_M * mm:g} mm,\n"
                 f"theta = psi = {START_TILT_DEG:g} deg; lowest corner (dot)",
                 xy=(START_X_M * mm, START_Y_M * mm), xytext=(8, 26), fontsize=7,
                 arrowprops={"arrowstyle": "-", "lw": 0.6})
    _dim(top, (-ax_, -ay_ - 6), (ax_, -ay_ - 6), f"opening {2 * ax_:g}")
    _dim(top, (-ax_ - 5, -ay_), (-ax_ - 5, ay_), f"{2 * ay_:g}", (-2.5, 0))
    _dim(top, (-kx, ky + 2), (kx, ky + 2), f"keyway {2 * kx:g} x {s.KEYWAY_DEPTH_M * mm:g}")
    _dim(top, (0, -hy - 3), (pitch, -hy - 3), f"pitch {pitch:g}")
    _dim(top, (-sw[0], -1.5), (sw[0], -1.5), f"switch {2 * sw[0]:g} x {2 * sw[1]:g}")
    top.text(-ax_ - u - 1, ay_ + u - 1, "opening if the box\nis off by 3 mm", fontsize=6.5,
             color="tab:blue", ha="right")
    top.text(ax_ + u + 0.8, -ay_ - 1.0, f"chamfer {c:g}", fontsize=6.5, color="0.35")
    top.text(-50, hy - 4, f"clearance {clearance_x_m() * mm:g} per side", fontsize=7)
    top.set_xlim(-52, 52)
    top.set_ylim(-hy - 6, hy + 2)
    top.set_aspect("equal")
    top.set_xlabel("x [mm] (along the row of slots)")
    top.set_ylabel("y [mm]")
    top.set_title("Top of the box at slot 3 (slot frame)", fontsize=10)
    # --- section y-z through the slot centre ----------------------------------------------
    t = s.PLATE_THICKNESS_M * mm
    depth = s.SEAT_DEPTH_M * mm
    sec.add_patch(Polygon([(-hy, 0), (-ay_ - c, 0), (-ay_, -c), (-ay_, -t), (-hy, -t)],
                          fc="#f2e28a", ec="k", lw=0.8))
    sec.add_patch(Polygon([(ay_ + c, 0), (hy, 0), (hy, -t), (ay_, -t), (ay_, -c)],
                          fc="#f2e28a", ec="k", lw=0.8))
    gy = -guide_inner_y_m() * mm
    sec.add_patch(Rectangle((-gy - 2, -depth), 2, depth - t, fc="0.7", ec="k", lw=0.6))
    sec.add_patch(Rectangle((-13, -depth - 2), 26, 2, fc="0.7", ec="k", lw=0.6))
    hinge = (s.HOOK_HINGE_Y_M * mm, s.HOOK_HINGE_Z_M * mm)
    tip = (s.HOOK_TIP_Y_M * mm, s.HOOK_TIP_Z_M * mm)
    sec.plot([hinge[0], hinge[0], tip[0]], [hinge[1], tip[1], tip[1]], color="tab:blue", lw=1.5)
    sec.add_patch(plt.Circle(tip, s.HOOK_TIP_RADIUS_M * mm, color="tab:blue"))
    sec.plot(*hinge, "o", color="tab:blue", ms=4, mfc="white")
    sy, h = s.SWITCH_SIZE_Y_M / 2 * mm, s.SWITCH_HEIGHT_M * mm
    sec.add_patch(Rectangle((-sy, -depth), 2 * sy, h, fc="#e8a0a0", ec="tab:red", lw=0.8))
    rp, rt = s.RIDGE_PROTRUSION_M * mm, s.RIDGE_TOP_HEIGHT_M * mm
    sec.add_patch(Polygon([(sy, -depth + rt - rp - 0.5), (sy + rp, -depth + rt),
                           (sy, -depth + rt)], fc="tab:red", ec="tab:red"))
    _dim(sec, (-hy + 3, 0), (-hy + 3, -depth), f"seat {depth:g}", (-2.5, 0))
    _dim(sec, (-ay_, 3), (ay_, 3), f"opening {2 * ay_:g}")
    _dim(sec, (hy - 2, 0), (hy - 2, -t), f"plate {t:g}", (3.5, 0))
    _dim(sec, (hy - 6, 0), (hy - 6, tip[1]), f"latch tip {-tip[1]:g}", (5, -4))
    sec.annotate(f"hook: hinge {-hinge[1]:g} below the top, spring "
                 f"{s.HOOK_STIFFNESS_NM_RAD:g} N m/rad", xy=hinge, xytext=(14, -12),
                 fontsize=7, arrowprops={"arrowstyle": "-", "lw": 0.6})
    sec.annotate(f"ridge {rp:g} proud, its top {rt:g} above the bottom", xy=(sy + rp,
                 -depth + rt), xytext=(10, -24), fontsize=7,
                 arrowprops={"arrowstyle": "-", "lw": 0.6})
    sec.text(-sy + 0.5, -depth + h - 4, f"switch\n{2 * sy:g} wide,\n{h:g} tall\n(seated)",
             fontsize=7)
    sec.text(-hy + 4.5, -depth + 4, f"-y guide at {gy:g}", fontsize=6.5)
    sec.set_xlim(-hy, hy + 12)
    sec.set_ylim(-depth - 4, h - depth + 6)
    sec.set_aspect("equal")
    sec.set_xlabel("y [mm]")
    sec.set_ylabel("z [mm] (0: the box top)")
    sec.set_title("Section across slot 3, the switch seated and latched", fontsize=10)
    fig.suptitle(f"e-stop box (sim/estop_scene.py): guides {guide_inner_x_m() * mm:g} mm "
                 "from the centre in x; all lengths in mm", fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m snapfit.scene_figure",
                                description="Draw the e-stop scene with its dimensions.")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT)
    p.add_argument("--force", action="store_true", help="replace an existing file")
    args = p.parse_args(argv)
    if args.out.exists() and not args.force:
        print(f"{args.out} exists; give --force to replace it", file=sys.stderr)
        return 2
    draw(args.out)
    print(f"wrote {args.out}\n\n{dimensions_markdown()}\n\n{start_pose_text()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
