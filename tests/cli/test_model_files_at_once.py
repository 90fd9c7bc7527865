"""``check`` reports every missing model file at once, each at its token.

The executor's setup reads the snap models, then the approach profiles, and stops at the
first kind that fails: ``check`` read through it showed the snap model's error alone, and
the three missing profile files only once that one was fixed.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

import dsl
from dsl.control_modes import VelocityMode
from runtime.snap_models import model_refs
from snapfit.cli import main
from tests.paths import TASKS


def test_check_of_the_fast_task_without_its_models_names_every_file(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The fast task copied to a folder without models/: the snap model and the profile of
    each of the three profiled searches, each an error at its quoted path."""
    path = tmp_path / "estop_button_fast.task"
    shutil.copy(TASKS / "estop_button_fast.task", path)
    task = dsl.load(path)
    [snap] = model_refs(task)
    profiles = [c for s in task.states.values() for c in s.constraints.values()
                if isinstance(c, VelocityMode) and c.profile is not None]
    assert len(profiles) == 3
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    heads = re.findall(rf"(?m)^{re.escape(str(path))}:(\d+):(\d+): error: (\w+ model) ", err)
    assert snap.keyword.pos is not None
    want = [(snap.keyword.pos.line, snap.keyword.pos.col, "snap model")]
    want += [(c.profile_pos.line, c.profile_pos.col, "approach model")
             for c in profiles if c.profile_pos is not None]
    assert [(int(line), int(col), what) for line, col, what in heads] == want
    assert err.count("(No such file or directory)") == 4
