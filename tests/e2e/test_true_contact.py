"""The simulator's own peak contact force beside the sensor's: MuJoCo's contact forces on
the tool, read every physics step, reported in ``sim_truth`` and never given to the runtime.
The net force on the tool (``peak_contact_force_n``) is checked step by step against the
tool's contacts summed independently, on real runs: the e-stop push and the peg in its hole."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import dsl
from runtime.run_options import RunOptions
from runtime.run_result import Status
from sim.contact_peak import ContactPeak, cfrc_ext_is_contacts_only, tool_body_ids
from sim.estop_scene import TOOL_BODY as ESTOP_TOOL_BODY
from sim.peg_scene import TOOL_BODY as PEG_TOOL_BODY
from snapfit.episode import build_episode
from snapfit.runner import RunReport, compile_for_scene, run_episode
from tests.sim.net_contact import net_contact_force_n

TASKS = Path(__file__).resolve().parents[2] / "tasks"
ESTOP = TASKS / "estop_button.yaml"


def test_the_true_peak_contact_force_is_reported_beside_the_sensors() -> None:
    report = run_episode(compile_for_scene(dsl.load(ESTOP)), 0, RunOptions())
    true_peak = report.sim_truth["peak_contact_force_n"]
    r = report.result
    # The snap onto the seat: the true impact is what the unfiltered sensor sees (the tool
    # is light: 0.2 kg between sensor and contact), far above the filtered peak.
    assert true_peak == pytest.approx(r.peak_raw_force_n, rel=0.15)
    assert true_peak > 1.5 * r.peak_force_n
    assert "peak_contact_force_n" not in r.summary()  # the runtime's summary has no truth
    assert "peak_point_contact_force_n" not in r.summary()
    assert 0.0 < report.sim_truth["peak_point_contact_force_n"]


def _run_checked(path: Path, tool_body: str, seed: int) -> tuple[RunReport, float]:
    """Run ``path``'s episode ``seed`` with the net peak checked after every physics step
    against the running maximum of the independent sum (and against a second ContactPeak
    that sums the contacts itself); returns the report and the largest net seen [N]."""
    compiled = compile_for_scene(dsl.load(path))
    ep = build_episode(compiled.task, seed)
    sim, robot = ep.sim, ep.robot
    assert cfrc_ext_is_contacts_only(sim.model)  # the scenes have no equality, no flex
    tool = {int(b) for b in tool_body_ids(sim.model, tool_body)}
    summed = ContactPeak(sim, tool_body, from_cfrc_ext=False)
    assert robot.contact_peak.reads_cfrc_ext and not summed.reads_cfrc_ext
    sample = robot._on_physics_step  # the truth's probe: wrapped, not replaced
    assert sample is not None
    largest = [0.0, 0]  # the running maximum [N], the samples whose net is not 0

    def sample_and_check() -> None:
        sample()
        summed.sample()
        net = float(np.linalg.norm(net_contact_force_n(sim, tool)))
        largest[0] = max(largest[0], net)
        largest[1] += net > 0.0
        peak = robot.contact_peak.peak_n
        assert abs(peak - largest[0]) <= 1e-9 * max(1.0, peak)
        assert abs(summed.peak_n - largest[0]) <= 1e-9 * max(1.0, peak)
        assert not sim.data.xfrc_applied.any()  # nothing else enters cfrc_ext

    robot._on_physics_step = sample_and_check
    report = run_episode(compiled, seed, RunOptions(), episode=ep)
    assert largest[1] > 100  # the check did see the tool in contact
    assert report.sim_truth["peak_contact_force_n"] == round(largest[0], 3)
    assert summed.peak_point_n == robot.contact_peak.peak_point_n
    return report, largest[0]


@pytest.mark.parametrize(("name", "tool_body"), [("estop_button.yaml", ESTOP_TOOL_BODY),
                                                  ("peg_in_hole.yaml", PEG_TOOL_BODY)])
def test_the_net_peak_is_the_tool_contacts_summed_at_every_step(name: str,
                                                               tool_body: str) -> None:
    """The e-stop push (flat faces on the box, the ridge over the hook, the seat) and the
    peg (chamfer, walls, bottom): the net from cfrc_ext is the contacts' sum to 1e-9."""
    report, largest = _run_checked(TASKS / name, tool_body, 0)
    assert report.result.status is Status.SUCCEEDED, report.result.reason
    assert math.isfinite(largest) and largest > 5.0
