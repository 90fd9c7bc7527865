"""The e-stop scene's dimensions as a table: one row per number of :mod:`sim.estop_scene`.

The rows are made from the scene's constants, never typed in again, so the table that
``assembly-run explain`` prints, the one in ``docs/estop_scene.md`` and the drawing
(``python -m snapfit.scene_figure``) cannot disagree with the model MuJoCo simulates.
Lengths are given in millimetres (the constants are SI).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sim import estop_scene as s


@dataclass(frozen=True)
class Dimension:
    """One dimension: a short name, its value [mm or deg or the unit given], what it is."""

    name: str
    value: float
    unit: str
    about: str

    def value_text(self) -> str:
        return f"{self.value:g} {self.unit}".rstrip()


def _mm(x_m: float) -> float:
    return round(x_m * 1000.0, 4)


def clearance_x_m() -> float:
    """Gap between the switch and the opening, per side, along x [m]."""
    return (s.SLOT_OPENING_X_M - s.SWITCH_SIZE_X_M) / 2


def clearance_y_m() -> float:
    """Gap between the switch and the opening, per side, along y [m]."""
    return (s.SLOT_OPENING_Y_M - s.SWITCH_SIZE_Y_M) / 2


def guide_inner_x_m() -> float:
    """x of the inner faces of a slot's side guides, from the slot centre [m]."""
    return s.SLOT_OPENING_X_M / 2 + 0.001


def guide_inner_y_m() -> float:
    """y of the inner face of a slot's -y guide, from the slot centre [m] (negative)."""
    return -(s.SLOT_OPENING_Y_M / 2 + 0.001)


def dimensions() -> list[Dimension]:
    """Every dimension of the box, the switch, the latch and their poses, in order."""
    return [
        Dimension("slots", s.N_SLOTS, "", "openings in a row along the box x axis"),
        Dimension("slot pitch", _mm(s.SLOT_PITCH_M), "mm",
                  "between neighbouring slot centres; slot i at x = (i - 3) * pitch"),
        Dimension("box top", _mm(2 * s.BOX_HALF_X_M), "mm", "length (x) of the box"),
        Dimension("box depth", _mm(2 * s.BOX_HALF_Y_M), "mm", "width (y) of the box"),
        Dimension("box top height", _mm(s.BOX_TOP_NOMINAL_M[2]), "mm",
                  "top surface above the floor; the box frame sits at its centre"),
        Dimension("box position", _mm(s.BOX_TOP_NOMINAL_M[0]), "mm",
                  "world x of the box frame, nominal (world y 0)"),
        Dimension("plate", _mm(s.PLATE_THICKNESS_M), "mm", "thickness of the top plate"),
        Dimension("opening x", _mm(s.SLOT_OPENING_X_M), "mm", "length of each opening"),
        Dimension("opening y", _mm(s.SLOT_OPENING_Y_M), "mm", "width of each opening"),
        Dimension("chamfer", _mm(s.SLOT_CHAMFER_M), "mm",
                  "45 deg chamfer on the top edges of the opening and its keyway"),
        Dimension("clearance x", _mm(clearance_x_m()), "mm",
                  "switch to opening, per side, along x"),
        Dimension("clearance y", _mm(clearance_y_m()), "mm",
                  "switch to opening, per side, along y"),
        Dimension("keyway width", _mm(2 * s.KEYWAY_HALF_WIDTH_M), "mm",
                  "notch in the opening's +y edge, centred on the slot, for the ridge"),
        Dimension("keyway depth", _mm(s.KEYWAY_DEPTH_M), "mm",
                  "how far the keyway reaches beyond the +y edge"),
        Dimension("guide x", _mm(guide_inner_x_m()), "mm",
                  "slot centre to the inner face of each side guide below the plate"),
        Dimension("guide -y", _mm(-guide_inner_y_m()), "mm",
                  "slot centre to the inner face of the -y guide below the plate"),
        Dimension("seat depth", _mm(s.SEAT_DEPTH_M), "mm",
                  "the seat (bottom stop) below the box top"),
        Dimension("switch x", _mm(s.SWITCH_SIZE_X_M), "mm", "switch length"),
        Dimension("switch y", _mm(s.SWITCH_SIZE_Y_M), "mm", "switch width"),
        Dimension("switch height", _mm(s.SWITCH_HEIGHT_M), "mm",
                  "switch height; seated, it stands 14 mm proud of the box top"),
        Dimension("tool length", _mm(s.TOOL_LENGTH_NOMINAL_M), "mm",
                  "flange to the switch bottom, nominal (the grasp error z_u adds to it)"),
        Dimension("ridge", _mm(s.RIDGE_PROTRUSION_M), "mm",
                  "how far the ridge stands out of the switch's +y face"),
        Dimension("ridge width", _mm(s.RIDGE_WIDTH_M), "mm", "along x"),
        Dimension("ridge top", _mm(s.RIDGE_TOP_HEIGHT_M), "mm",
                  "the ridge's flat retaining face above the switch bottom (45 deg lead-in "
                  "below it)"),
        Dimension("hook tip y", _mm(s.HOOK_TIP_Y_M), "mm",
                  "the latch tip's axis at rest, from the slot centre (0.6 mm off the "
                  "switch face when centred)"),
        Dimension("hook tip depth", _mm(-s.HOOK_TIP_Z_M), "mm",
                  "the latch tip below the box top"),
        Dimension("hook tip radius", _mm(s.HOOK_TIP_RADIUS_M), "mm", "capsule radius"),
        Dimension("hook hinge", _mm(-s.HOOK_HINGE_Z_M), "mm",
                  f"hinge (axis x) below the box top, at y = {_mm(s.HOOK_HINGE_Y_M):g} mm"),
        Dimension("latch stiffness", s.HOOK_STIFFNESS_NM_RAD, "N m/rad",
                  f"spring of each hook, preloaded by {math.degrees(s.HOOK_PRELOAD_RAD):.2g} "
                  f"deg against its stop"),
        Dimension("latch travel", round(math.degrees(s.HOOK_RANGE_RAD), 1), "deg",
                  "how far a hook can swing open"),
    ]


def dimensions_text() -> str:
    """The table as plain text (``assembly-run explain``)."""
    rows = dimensions()
    width = max(len(d.name) for d in rows)
    vwidth = max(len(d.value_text()) for d in rows)
    return "\n".join(f"  {d.name:<{width}}  {d.value_text():>{vwidth}}  {d.about}"
                     for d in rows)


def dimensions_markdown() -> str:
    """The table as Markdown (``docs/estop_scene.md``)."""
    lines = ["| dimension | value | what it is |", "| --- | --- | --- |"]
    lines += [f"| {d.name} | {d.value_text()} | {d.about} |" for d in dimensions()]
    return "\n".join(lines)
