"""``run --step`` shows the values that tripped each transition, not only the condition."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from snapfit.cli import main
from tests.golden import assert_golden

ROOT = Path(__file__).resolve().parents[2]
ESTOP = str(ROOT / "tasks" / "estop_button.task")


def test_step_prints_the_tripping_values(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                         monkeypatch: pytest.MonkeyPatch,
                                         request: pytest.FixtureRequest) -> None:
    """Seed 0, go on at the first three transitions, stop at the fourth: each prompt names
    every compared quantity with its value and unit (pinned in
    tests/golden/run/step_values.txt), e.g. Fz past 3 N when the slow z search ends."""
    monkeypatch.setattr("sys.stdin", io.StringIO("\n\n\nq\n"))
    assert main(["run", ESTOP, "--step", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    # The prompt's line ends without a newline (the answer is typed there): split on "[t =".
    text = out.replace("Enter: go on, q: stop here > ", "\n")
    prompts = [line for line in text.splitlines()
               if line.startswith(("[t =", "  values:"))]
    assert len(prompts) == 8
    joined = "\n".join(prompts)
    fz = joined.split("(Fz > 3 N)\n  values: Fz = ", 1)[1].split(" N", 1)[0]
    assert float(fz) > 3.0  # the value shown is the one that passed the bound
    assert_golden("run/step_values.txt", "\n".join(prompts) + "\n", request)
