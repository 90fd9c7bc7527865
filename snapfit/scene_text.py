"""The built-in scene's dimensions, as ``assembly-run explain`` prints them.

The numbers are the scene model's own (:mod:`sim.estop_dimensions`); the drawing and the
table with their explanation are in ``docs/estop_scene.md``.
"""

from __future__ import annotations

from dsl import model as m
from sim.estop_dimensions import dimensions_text
from snapfit.episode import slot_of


def scene_lines(task: m.Task) -> list[str]:
    """The scene section of ``explain``: the e-stop box's dimensions; nothing for others."""
    if task.scene.name != "estop_box":
        return []
    return [f"scene estop_box, slot {slot_of(task)} (sim/estop_scene.py; drawn in "
            "docs/estop_scene.md)", dimensions_text(), ""]
