"""The tick's buffers (runtime.tick_buffers): the frame's parts ARE the tick's arguments and
results and the body of a trace row; the start-up Newton converges; the impact probe finds
where each output moves the flange and leaves the law as it found it."""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest

from runtime.tick_buffers import TickBuffers
from runtime.trace import Trace, TraceLayout
from solver.compile import CompiledTask, compile_task
from tests.runtime.fake_robot import FakeRobot
from tests.runtime.tasks import probe_task

SLOT = (np.array([0.5, 0.0, 0.1]), np.eye(3))
Q0 = np.array([0.51, 0.005, 0.1 + 0.15 + 0.05, 0.0, 0.0, np.pi])


@cache
def _compiled() -> CompiledTask:
    return compile_task(probe_task(), {"slot": SLOT})


def _trace(n_estimators: int) -> Trace:
    c = _compiled()
    names = tuple(f"e{k}" for k in range(n_estimators))
    return Trace(TraceLayout(c.tick.n_joints, c.output_names, c.output_is_angle, names),
                 tuple(s.name for s in c.states))


@pytest.mark.parametrize("n_estimators", [0, 2])
def test_a_copy_of_the_frame_is_the_row_body_of_the_tick_buffers(n_estimators: int) -> None:
    tb = TickBuffers(_compiled().tick, n_estimators)
    for part in (tb.in_p, tb.in_r, tb.in_w, tb.out_y, tb.out_fy, tb.out_qdot, tb.frame_q,
                 tb.frame_raw, *((tb.frame_est,) if n_estimators else ())):
        assert np.shares_memory(part, tb.frame)
    assert not np.shares_memory(tb.in_ff, tb.frame)  # the law's inputs are not traced
    trace = _trace(n_estimators)
    cols = tb.body_columns(trace.slices)
    tb.frame[:] = np.arange(tb.frame.size)
    row = trace.next_row()
    row[cols] = tb.frame
    for group, part in (("p", tb.in_p), ("r", tb.in_r), ("wrench", tb.in_w),
                        ("y", tb.out_y), ("f_y", tb.out_fy), ("qdot", tb.out_qdot),
                        ("q", tb.frame_q), ("wrench_raw", tb.frame_raw)):
        np.testing.assert_array_equal(row[trace.slices[group]], part)
    if n_estimators:
        np.testing.assert_array_equal(row[trace.slices["estimates"]], tb.frame_est)


def test_a_trace_laid_out_otherwise_is_refused() -> None:
    tb = TickBuffers(_compiled().tick, 1)
    with pytest.raises(AssertionError):
        tb.body_columns(_trace(0).slices)  # no estimate columns for the frame's two


def test_converge_reaches_the_feature_coordinates_of_the_pose_read() -> None:
    tb = TickBuffers(_compiled().tick, 0)
    tb.read(FakeRobot(Q0, floor_z_m=0.1))
    tb.in_weight[:] = 1.0
    tb.converge()
    assert not tb.in_weight.any()  # no output is driven before the first state
    chi = tb.in_chi.copy()
    tb.eval()
    np.testing.assert_allclose(tb.out_chi, chi, atol=1e-12)  # a fixed point
    np.testing.assert_allclose(tb.out_y[:3], [0.01, 0.005, 0.05], atol=1e-12)


def test_the_probe_finds_each_outputs_flange_velocity_and_restores_the_law() -> None:
    tb = TickBuffers(_compiled().tick, 0)
    tb.read(FakeRobot(Q0, floor_z_m=0.1))
    tb.converge()
    tb.in_weight[:] = 1.0
    tb.in_qmax[0] = 10.0
    tb.in_kp[:] = 3.0
    tb.in_ff[:] = [0.0, 0.0, -0.02, 0.0, 0.0, 0.0]
    tb.in_kf[2] = 5e-4
    law = tb.in_ff.copy(), tb.in_kp.copy(), tb.in_kf.copy()
    for i in range(3):  # x, y, z of the slot: the flange's axes, about 1 m/s per 1 m/s
        np.testing.assert_allclose(tb.flange_velocity_of(i), np.eye(3)[i], atol=2e-4)
    # theta tilts the tool about its tip, 0.15 m below the flange: the flange moves in x.
    np.testing.assert_allclose(tb.flange_velocity_of(4), [-0.15, 0.0, 0.0], atol=1e-4)
    for before, now in zip(law, (tb.in_ff, tb.in_kp, tb.in_kf), strict=True):
        np.testing.assert_array_equal(before, now)
