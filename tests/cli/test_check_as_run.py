"""``check`` refuses what ``run`` refuses about the file, with the same message and place.

Each case is the shipped .task file with one edit that only the solver or the simulator can
judge (the file alone is well formed); ``check`` and ``run`` must both exit 2 and print the
same text, which names a line and column. ``run`` stops before its first control tick,
so no run folder is written.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from snapfit.cli import main
from tests.paths import beside_task_models

ROOT = Path(__file__).resolve().parents[2]
TASK = (ROOT / "tasks" / "estop_button.task").read_text(encoding="utf-8")

CASES = {
    "dependent_outputs": ("outputs x y z phi theta psi",
                          "outputs x y z phi theta psi\noutput s = x + y", "not independent"),
    "unknown_joint": ("joints shoulder_pan", "joints shoulder_pa", "unknown joint"),
    "unknown_scene_frame": ("frame slot = scene slot", "frame slot = scene slott",
                            "scene has no frame 'slott'"),
    "negative_friction": ("slot=3", "slot=3 friction=-1", "friction is a positive number"),
    "filter_below_a_timestep": ("filter 10 ms", "filter 0.1 ms",
                                "a filter of 0.1 ms is shorter than one physics step (1 ms)"),
    "unknown_flange_site": ("flange flange  #", "flange flang  #", "flang"),
    "snap_model_missing": ('snap(model="models/snap.json")', 'snap(model="models/none.json")',
                           "cannot read the snap model"),
    "approach_profile_missing": ("move y at -12 mm/s\n",
                                 'move y at -12 mm/s profile "models/none.json"\n',
                                 "cannot read the approach model (No such file or "
                                 "directory)"),
}


def _errors(err: str, path: Path) -> str:
    """The error diagnostics of ``err``: run prints the file's warnings as it loads it,
    before the solver refuses it (e.g. of an extra output no state constrains); check,
    refusing the file, prints its errors alone."""
    blocks = re.split(rf"(?m)^(?={re.escape(str(path))}:)", err)
    return "".join(b for b in blocks if ": warning: " not in b.split("\n", 1)[0])


@pytest.mark.parametrize("case", sorted(CASES))
def test_check_refuses_what_run_refuses_with_the_same_text(
        case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """check and run: exit 2, one identical positioned message."""
    old, new, words = CASES[case]
    assert old in TASK
    path = beside_task_models(tmp_path) / f"{case}.task"
    path.write_text(TASK.replace(old, new, 1), encoding="utf-8")
    assert main(["check", str(path)]) == 2
    checked = _errors(capsys.readouterr().err, path)
    assert main(["run", str(path), "--out", str(tmp_path / "runs")]) == 2
    ran = _errors(capsys.readouterr().err, path)
    assert checked == ran
    assert words in checked
    assert checked.startswith(f"{path}:")  # file:line:col
    assert not (tmp_path / "runs").exists() or not any((tmp_path / "runs").iterdir())
