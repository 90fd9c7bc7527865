"""``run --from SNAPSHOT --seed N``: a resumed run keeps the snapshot's seed, so another
seed is refused (exit 2) instead of silently running the snapshot's (issue 9)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from snapfit.cli import main
from tests.golden import assert_golden

ROOT = Path(__file__).resolve().parents[2]
ESTOP = str(ROOT / "tasks" / "estop_button.task")


def test_from_with_another_seed_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                           request: pytest.FixtureRequest) -> None:
    """Seed 0's snapshot with --seed 5: exit 2 with the message pinned in
    tests/golden/run/from_with_another_seed.txt, and no run folder is made; --seed 0 (the
    snapshot's own) is accepted."""
    assert main(["run", ESTOP, "--until", "slow_z_search", "--json",
                 "--out", str(tmp_path / "a")]) == 0
    shot = json.loads(capsys.readouterr().out)["snapshot"]
    out = tmp_path / "b"
    assert main(["run", ESTOP, "--from", shot, "--seed", "5", "--out", str(out)]) == 2
    err = capsys.readouterr().err.replace(shot, "SNAPSHOT")
    assert_golden("run/from_with_another_seed.txt", err, request)
    assert not out.exists() or not any(out.iterdir())
    assert main(["run", ESTOP, "--from", shot, "--seed", "0", "--until", "level_on_top",
                 "--json", "--out", str(out)]) == 0
    assert json.loads(capsys.readouterr().out)["seed"] == 0
