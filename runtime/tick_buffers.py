"""The fused tick's arguments and results: allocated once, bound to the compiled function,
and laid out as the body of a trace row.

The tick (solver.controller) is one compiled function called through a ``FunctionBuffer``
bound to these numpy arrays: nothing is converted or allocated per tick (docs/architecture.md,
"The control tick"). The trace's groups time .. qdot (.. estimates) are one frame whose
parts ARE the tick's buffers p, r, wrench (inputs 0, 1, 6) and y, f_y, qdot (results 1, 2,
3): a row's body is then one copy of the frame (a fifth of the cost of a concatenate of the
eight). The time and state columns lead it (the state written on entering one), the
estimates (and their std) follow, written when an estimator updates (runtime.estimation).

Besides the loop's ticks, the tick is evaluated at start-up: :meth:`TickBuffers.converge`
(Newton iterations that converge the feature coordinates before the first tick) and
:meth:`TickBuffers.flange_velocity_of` (the probe of the impact-speed cap, runtime.impact).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from typing import Any

import numpy as np

from runtime.robot import Robot
from solver.controller import TickProblem

FRAME_GROUPS = ("time", "state", "q", "p", "r", "wrench", "wrench_raw", "y", "f_y", "qdot",
                "estimates")
"""The trace groups the frame holds, in its order (the trace's ``TraceLayout`` keeps them
adjacent in the same order: :meth:`TickBuffers.body_columns` checks it)."""
# Newton iterations that converge the feature coordinates before the first tick.
INITIAL_NEWTON_CALLS = 30
# The output speed [m/s] of the probe that finds where an output moves the flange
# (runtime.impact): small, so that no joint meets its speed limit.
PROBE_SPEED_M_S = 1e-3


class TickBuffers:
    """The buffers of tick ``tp`` for a task with ``n_estimators`` estimators."""

    def __init__(self, tp: TickProblem, n_estimators: int) -> None:
        self.inputs = [np.zeros(n) for n in tp.input_sizes]
        self.results = [np.zeros(n) for n in tp.output_sizes]
        nj = tp.n_joints
        sizes = [1, 1, nj, 3, 9, 6, 6, tp.output_sizes[1], tp.output_sizes[2], nj,
                 2 * n_estimators]
        assert sizes[3:6] == [tp.input_sizes[i] for i in (0, 1, 6)]
        assert tp.output_sizes[3] == nj
        self.n_estimators = n_estimators
        self.frame = np.zeros(sum(sizes))
        (self.frame_time, self.frame_state, self.frame_q, self.inputs[0], self.inputs[1],
         self.inputs[6], self.frame_raw, self.results[1], self.results[2], self.results[3],
         self.frame_est) = np.split(self.frame, np.cumsum(sizes)[:-1].tolist())
        (self.in_p, self.in_r, self.in_jq, self.in_chi, self.in_chi_u, self.in_chi_u_dot,
         self.in_w, self.in_ff, self.in_kp, self.in_yref, self.in_kf, self.in_fd,
         self.in_weight, self.in_qmax) = self.inputs
        self.out_chi, self.out_y, self.out_fy, self.out_qdot, self.out_monitor = self.results
        self.in_r33 = self.in_r.reshape(3, 3)  # row-major views: no reshape per tick
        self.in_jq6 = self.in_jq.reshape(6, nj)
        buf: Any
        buf, self.eval = tp.callable.buffer()
        for i, a in enumerate(self.inputs):
            buf.set_arg(i, a.data)
        for i, a in enumerate(self.results):
            buf.set_res(i, a.data)
        self._buf = buf  # keeps the buffer (and the views) alive

    def body_columns(self, slices: Mapping[str, slice]) -> slice:
        """The columns of a trace row that are the frame, from the trace's group ``slices``."""
        body = FRAME_GROUPS if self.n_estimators else FRAME_GROUPS[:-1]
        assert all(g in slices for g in body) and all(
            slices[a].stop == slices[b].start for a, b in itertools.pairwise(body)), \
            "the trace's groups time .. qdot (.. estimates) are adjacent"
        cols = slice(slices["time"].start, slices[body[-1]].stop)
        assert cols.stop - cols.start == self.frame.size
        return cols

    def read(self, robot: Robot) -> None:
        """The tick's sensor inputs from ``robot`` (the loop inlines this: a call a tick)."""
        # Slice assignment: the copy of np.copyto without its dispatch (a third of the cost).
        self.in_p[:] = robot.flange_position()
        self.in_r33[:] = robot.flange_rotation()
        self.in_jq6[:] = robot.flange_jacobian()
        self.in_w[:] = robot.wrench()

    def converge(self) -> None:
        """Converge the feature coordinates at the pose read, with no output weighted."""
        self.in_weight[:] = 0.0
        for _ in range(INITIAL_NEWTON_CALLS):
            self.eval()
            self.in_chi[:] = self.out_chi

    def flange_velocity_of(self, i: int) -> np.ndarray:
        """The flange's linear velocity [m/s] per 1 m/s of output ``i`` alone, now: one
        evaluation of the tick with only that output's feed-forward (the next tick's
        evaluation overwrites what it leaves in the results)."""
        saved = self.in_ff.copy(), self.in_kp.copy(), self.in_kf.copy()
        self.in_ff[:] = 0.0
        self.in_kp[:] = 0.0
        self.in_kf[:] = 0.0
        self.in_ff[i] = PROBE_SPEED_M_S
        self.eval()
        self.in_ff[:], self.in_kp[:], self.in_kf[:] = saved
        return np.asarray(self.in_jq6[:3] @ self.out_qdot / PROBE_SPEED_M_S)
