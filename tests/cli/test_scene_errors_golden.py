"""Golden files: the refusals only the scene, the robot model or the solver can make, in
both syntaxes, at the token they are about.

Each case is a shipped task file (``.task`` and ``.yaml``) with one edit the file alone
cannot judge (a slot the box lacks or a boolean for it, a misspelt site, scene parameter,
scene frame, robot model or scene name). ``check`` must exit 2 and print the text pinned in
tests/golden/cli/scene_errors/: the line and column of the edited token (not of its
block), the source line with a caret, and a "did you mean" where a near name exists.
Rewrite with ``pytest --update-golden``.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from snapfit.cli import main
from tests.golden import assert_golden
from tests.paths import beside_task_models

ROOT = Path(__file__).resolve().parents[2]
# case -> {syntax: (shipped text, edited text)}
CASES = {
    "slot_out_of_range": {"task": ("slot=3:", "slot=6:"), "yaml": ("slot: 3 ", "slot: 6 ")},
    # YAML reads yes as a boolean, which an int check took as 1: the robot went to slot 1.
    "slot_a_boolean": {"task": ("slot=3:", "slot=yes:"), "yaml": ("slot: 3 ", "slot: yes ")},
    "scene_parameter_misspelt": {"task": ("slot=3:", "slott=3:"),
                                 "yaml": ("slot: 3 ", "slott: 3 ")},
    "sensor_site_misspelt": {"task": ("ft_sensor ft_sensor", "ft_sensor ft_sensr"),
                             "yaml": ("ft_sensor: ft_sensor", "ft_sensor: ft_sensr")},
    "joint_misspelt": {"task": ("joints shoulder_pan", "joints shoulder_pa"),
                       "yaml": ("joints: [shoulder_pan", "joints: [shoulder_pa")},
    "scene_frame_misspelt": {"task": ("frame slot = scene slot", "frame slot = scene slott"),
                             "yaml": ("slot: {scene: slot}", "slot: {scene: slott}")},
    "robot_model_misspelt": {"task": ("robot ur5e:", "robot ur5:"),
                             "yaml": ("model: ur5e", "model: ur5")},
    "scene_name_misspelt": {"task": ("scene estop_box", "scene estop_bx"),
                            "yaml": ("name: estop_box", "name: estop_bx")},
}
PARAMS = [(case, syntax) for case in sorted(CASES) for syntax in ("task", "yaml")]


@pytest.mark.parametrize(("case", "syntax"), PARAMS, ids=[f"{c}-{s}" for c, s in PARAMS])
def test_a_scene_or_robot_mistake_is_shown_at_its_token(
        case: str, syntax: str, tmp_path: Path, capsys: pytest.CaptureFixture[str],
        request: pytest.FixtureRequest) -> None:
    """check exits 2 with the pinned positioned text (source line, caret, did-you-mean)."""
    old, new = CASES[case][syntax]
    shipped = (ROOT / "tasks" / f"estop_button.{syntax}").read_text(encoding="utf-8")
    assert shipped.count(old) == 1
    path = beside_task_models(tmp_path) / f"{case}.{syntax}"
    path.write_text(shipped.replace(old, new), encoding="utf-8")
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert_golden(f"cli/scene_errors/{case}_{syntax}.txt",
                  err.replace(str(tmp_path) + "/", ""), request)


NAMES = ["sensor_site_misspelt", "joint_misspelt", "scene_frame_misspelt",
         "robot_model_misspelt", "scene_name_misspelt"]


@pytest.mark.parametrize("case", NAMES)
def test_a_misspelt_name_of_a_task_file_has_its_caret_on_the_name(
        case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """In the .task syntax, as in YAML, the column is where the misspelt name starts,
    not the statement's keyword (``ft_sensor ft_sensr``: at ``ft_sensr``)."""
    old, new = CASES[case]["task"]
    name = next(w for w in re.findall(r"\w+", new) if w not in re.findall(r"\w+", old))
    shipped = (ROOT / "tasks" / "estop_button.task").read_text(encoding="utf-8")
    path = beside_task_models(tmp_path) / f"{case}.task"
    path.write_text(shipped.replace(old, new), encoding="utf-8")
    assert main(["check", str(path)]) == 2
    first = capsys.readouterr().err.splitlines()[0]
    line, col = map(int, re.match(r".*?\.task:(\d+):(\d+):", first).groups())  # type: ignore[union-attr]
    text = path.read_text(encoding="utf-8").splitlines()[line - 1]
    assert re.match(rf"{name}\b", text[col - 1:]), (first, text)
