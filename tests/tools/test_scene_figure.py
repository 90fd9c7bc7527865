"""The e-stop scene documented from its model: the table, the drawing, the start pose.

docs/estop_scene.md quotes the generated table and start-pose figures verbatim, so a
change of the scene's constants that is not carried into the docs fails here.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import dsl
from sim import estop_scene as s
from sim.estop_dimensions import dimensions, dimensions_markdown, dimensions_text
from snapfit import scene_figure as fig
from snapfit.cli import main

ROOT = Path(__file__).resolve().parents[2]
DOC = (ROOT / "docs" / "estop_scene.md").read_text(encoding="utf-8")


def test_the_docs_quote_the_generated_table_and_start_pose() -> None:
    """The Markdown table and the start-pose lines in docs/estop_scene.md are the
    generated ones, character for character."""
    assert dimensions_markdown() in DOC
    assert fig.start_pose_text() in DOC


def test_the_table_holds_every_dimension_the_issue_names() -> None:
    """Opening, clearance, slot spacing, depth, keyway and latch are all there, with the
    scene's values (a clearance is half the difference of opening and switch)."""
    rows = {d.name: d for d in dimensions()}
    for name in ("opening x", "opening y", "clearance x", "clearance y", "slot pitch",
                 "seat depth", "keyway width", "keyway depth", "hook tip y",
                 "latch stiffness", "chamfer", "plate"):
        assert name in rows
    assert rows["clearance y"].value == pytest.approx(
        (s.SLOT_OPENING_Y_M - s.SWITCH_SIZE_Y_M) / 2 * 1000)
    assert rows["slot pitch"].value == pytest.approx(s.SLOT_PITCH_M * 1000)


def test_the_start_pose_is_the_shipped_tasks_and_its_margins_hold() -> None:
    """The figure's start pose is the shipped task's approach setpoints; from it the lowest
    corner lands on the flat top and inside the opening's x span for the box's worst
    +-3 mm offsets (positive margins), and hangs 3.5 mm below the tip."""
    task = dsl.load(ROOT / "tasks" / "estop_button.task")
    c = task.states["approach"].constraints
    assert c["x"].setpoint_si == pytest.approx(fig.START_X_M)  # type: ignore[union-attr]
    assert c["y"].setpoint_si == pytest.approx(fig.START_Y_M)  # type: ignore[union-attr]
    for out in ("theta", "psi"):
        assert c[out].setpoint_si == pytest.approx(  # type: ignore[union-attr]
            math.radians(fig.START_TILT_DEG))
    g = fig.start_pose_geometry()
    assert g.margin_y_m > 0 and g.margin_x_m > 0
    assert g.corner[0] < 0 and g.corner[1] > 0  # towards -x; on the +y side of the slot
    assert -g.corner[2] == pytest.approx(0.0035, abs=1e-4)


def test_the_figure_command_draws_and_never_overwrites(tmp_path: Path) -> None:
    """python -m snapfit.scene_figure --out X writes a PNG; a second time it refuses (2)."""
    from PIL import Image

    out = tmp_path / "scene.png"
    assert fig.main(["--out", str(out)]) == 0
    with Image.open(out) as im:
        assert im.format == "PNG" and im.size[0] > 1000
    assert fig.main(["--out", str(out)]) == 2


def test_explain_prints_the_scene_dimensions(capsys: pytest.CaptureFixture[str]) -> None:
    """explain of an e-stop task prints the dimension table; of the peg task, none."""
    assert main(["explain", str(ROOT / "tasks" / "estop_button.task")]) == 0
    assert dimensions_text() in capsys.readouterr().out
    assert main(["explain", str(ROOT / "tasks" / "peg_downward.task")]) == 0
    assert "slot pitch" not in capsys.readouterr().out
