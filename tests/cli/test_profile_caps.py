"""``check`` and ``explain`` warn of the impact-speed cap of a learned profile's fast phase.

A velocity with ``profile "FILE"`` enters its state at the profile's fast speed, and that is
the speed ``run`` caps (docs/impact.md): ``check`` predicts it at home as it does a plain
velocity's, in the same words, at the profile's path, and ``explain`` shows the capped
speed beside the profile's fast speed.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from snapfit.cli import main
from tests.golden import assert_golden
from tests.paths import ROOT, TASK_MODELS, beside_task_models

FAST = ROOT / "tasks" / "estop_button_fast.task"
DROP = 'move z at -30 mm/s profile "models/approach.json"'
WHOSE = ' (the fast phase of its profile "{}")'


def test_check_of_the_shipped_fast_task_predicts_no_cap(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
        request: pytest.FixtureRequest) -> None:
    """learn approach keeps every fast speed under the run's cap, so check of the shipped
    fast task warns of none (its drop was learned at 90 mm/s, which run capped to 42.8 and
    check, once it knew profiles, warned of; golden)."""
    monkeypatch.chdir(ROOT)
    assert main(["check", "tasks/estop_button_fast.task"]) == 0
    out = capsys.readouterr()
    assert "capped" not in out.err
    # The snap model's note names the model by its absolute path: the checkout's own.
    text = (out.err + out.out).replace(f"--evaluate {ROOT}/", "--evaluate ")
    assert_golden("tools/check_estop_button_fast.txt", text, request)


def _edited(tmp_path: Path, fast_m_s: float) -> Path:
    """The fast task in ``tmp_path``, drop's profile read from ``edited.json``: the shipped
    model with drop's fast speed set by hand to ``fast_m_s``."""
    model = json.loads((TASK_MODELS / "approach.json").read_text(encoding="utf-8"))
    model["profiles"]["drop"]["fast_speed"] = fast_m_s
    (tmp_path / "edited.json").write_text(json.dumps(model), encoding="utf-8")
    text = FAST.read_text(encoding="utf-8")
    assert text.count(DROP) == 1
    path = beside_task_models(tmp_path) / "t.task"
    path.write_text(text.replace(DROP, 'move z at -30 mm/s profile "edited.json"'),
                    encoding="utf-8")
    return path


def _warning(err: str, state: str) -> str:
    [line] = [ln for ln in err.splitlines() if f"warning: state '{state}'" in ln]
    return line


def test_a_hand_edited_fast_speed_warns_as_a_plain_velocity_does(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """fast_speed -0.3 m/s: check warns in the words of a plain -300 mm/s velocity, with
    the profile named; explain shows the capped speed beside the 300 mm/s."""
    path = _edited(tmp_path, -0.3)
    assert main(["check", str(path)]) == 0
    profiled = _warning(capsys.readouterr().err, "drop")
    assert "[states.drop.constraints.z.profile]" in profiled
    plain_path = tmp_path / "plain.task"
    plain_path.write_text(path.read_text(encoding="utf-8").replace(
        'move z at -30 mm/s profile "edited.json"', "move z at -300 mm/s"), encoding="utf-8")
    assert main(["check", str(plain_path)]) == 0
    plain = _warning(capsys.readouterr().err, "drop")
    assert "[states.drop.z]" in plain
    words = profiled.split(": warning: ", 1)[1].rsplit(" [", 1)[0]
    assert words.replace(WHOSE.format("edited.json"), "") == (
        plain.split(": warning: ", 1)[1].rsplit(" [", 1)[0])
    assert "its approach speed on z, 300 mm/s" + WHOSE.format("edited.json") in words
    capped = words.split("is capped to ", 1)[1].split(" mm/s", 1)[0]
    assert main(["explain", str(path)]) == 0
    out = capsys.readouterr().out
    [line] = [ln for ln in out.splitlines() if ln.startswith("  drop z (edited.json): ")]
    assert line.startswith(f"  drop z (edited.json): 300.00 mm/s (capped to {capped}")
    assert "warning: state 'drop': its approach speed on z, 300 mm/s" in out


def test_a_fast_phase_under_the_cap_is_not_warned(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """fast_speed -35 mm/s (an impact under the 120 N raw_force limit at home): no warning,
    and explain shows the fast speed alone."""
    path = _edited(tmp_path, -0.035)
    assert main(["check", str(path)]) == 0
    assert "warning: state 'drop'" not in capsys.readouterr().err
    assert main(["explain", str(path)]) == 0
    out = capsys.readouterr().out
    assert "  drop z (edited.json): 35.00 mm/s until z = " in out
