"""The state-machine executor: runs a compiled task against anything that is a ``Robot``.

Lifecycle (each hook runs once, in this order, except ``update`` which runs every tick):

``setup``       bind the tick function to preallocated buffers, compile every condition
                into closures. Costly; never during motion.
``initialise``  read the robot once, converge the feature coordinates from the measured
                flange pose, enter the initial state.
``update``      one control tick (docs/architecture.md, "The control tick"): read
                sensors -> (estimators) -> controller outputs and forces -> detectors and
                conditions -> switch state -> joint rates of the active state -> safety
                -> command -> trace. Returns a :class:`Status`.
``terminate``   stop the robot and freeze the result.

:func:`run` drives the whole lifecycle and returns a :class:`RunResult`.
"""

from __future__ import annotations

import itertools
import math
import time
from typing import Any

import numpy as np

from dsl.elements import element_end
from dsl.errors import SnapfitError
from runtime.estimator import CoordinateEstimator, build_estimators
from runtime.impact import ImpactCaps
from runtime.joint_shaping import JointShaping
from runtime.motion import RateTracker, reads_rate
from runtime.profiles import ProfileDriver, load_speed_profiles
from runtime.robot import Robot
from runtime.run_options import RunOptions
from runtime.run_result import RunResult, Status
from runtime.safety import SafetyMonitor
from runtime.setpoints import SetpointDriver
from runtime.signal_buffer import SignalBuffer
from runtime.snap_models import load_snap_models
from runtime.stores import StateStores, stored_names
from runtime.trace import SafetyStop, StateVisit, Trace, TraceLayout
from runtime.transitions import StateExits
from solver.compile import REF_ENTRY, CompiledState, CompiledTask

# Newton iterations that converge the feature coordinates before the first tick.
INITIAL_NEWTON_CALLS = 30
# The output speed [m/s] of the probe that finds where an output moves the flange
# (runtime.impact): small, so that no joint meets its speed limit.
_PROBE_SPEED_M_S = 1e-3


# Status.RUNNING as a plain name: an Enum member through its class costs ~0.25 us a lookup
# (Python 3.11), and the loop asks several times a tick.
_RUNNING = Status.RUNNING


class Executor:
    """Runs one compiled task on one robot. See the module docstring for the lifecycle."""

    def __init__(self, compiled: CompiledTask, robot: Robot, options: RunOptions,
                 chi_u_initial: np.ndarray | None = None) -> None:
        self.compiled = compiled
        self.robot = robot
        self.options = options
        tp = compiled.tick
        if robot.n_joints != tp.n_joints:
            raise ValueError(f"robot has {robot.n_joints} joints, task {tp.n_joints}")
        self._chi_u0 = (np.zeros(tp.n_uncertain) if chi_u_initial is None
                        else np.asarray(chi_u_initial, dtype=float))

    # --- setup ---------------------------------------------------------------------------
    def setup(self) -> None:
        """Allocate every buffer and compile every condition (before any motion)."""
        c = self.compiled
        tp = c.tick
        self.inputs = [np.zeros(n) for n in tp.input_sizes]
        self.results = [np.zeros(n) for n in tp.output_sizes]
        # The trace's groups q .. qdot as one frame whose parts ARE the tick's buffers p, r,
        # wrench (inputs 0, 1, 6) and y, f_y, qdot (results 1, 2, 3): a row's body is then
        # one copy of the frame (a fifth of the cost of a concatenate of the eight). The
        # time and state columns lead it (the state written on entering one), the
        # estimates (and their std) follow, written when an estimator updates (_estimate).
        nj = tp.n_joints
        sizes = [1, 1, nj, 3, 9, 6, 6, tp.output_sizes[1], tp.output_sizes[2], nj,
                 2 * len(c.task.estimators)]
        assert sizes[3:6] == [tp.input_sizes[i] for i in (0, 1, 6)]
        assert tp.output_sizes[3] == nj
        self._frame = np.zeros(sum(sizes))
        (self._frame_time, self._frame_state, self._frame_q, self.inputs[0], self.inputs[1],
         self.inputs[6], self._frame_raw, self.results[1], self.results[2], self.results[3],
         self._frame_est) = np.split(self._frame, np.cumsum(sizes)[:-1].tolist())
        (self.in_p, self.in_r, self.in_jq, self.in_chi, self.in_chi_u, self.in_chi_u_dot,
         self.in_w, self.in_ff, self.in_kp, self.in_yref, self.in_kf, self.in_fd,
         self.in_weight, self.in_qmax) = self.inputs
        self.out_chi, self.out_y, self.out_fy, self.out_qdot, self.out_monitor = self.results
        self._in_r33 = self.in_r.reshape(3, 3)
        self._in_jq6 = self.in_jq.reshape(6, tp.n_joints)
        # The robot's joint limits are kept and, if it is redundant, a posture towards
        # where it starts (runtime.joint_shaping); an arm without either needs no shaping.
        robot = self.robot
        lo, hi = robot.joint_limits()
        self._shaping: JointShaping | None = JointShaping(
            lo, hi, robot.joint_positions().copy(), robot.control_period_s)
        if not self._shaping.needed:
            self._shaping = None
        buf: Any
        buf, self._eval = tp.callable.buffer()
        for i, a in enumerate(self.inputs):
            buf.set_arg(i, a.data)
        for i, a in enumerate(self.results):
            buf.set_res(i, a.data)
        self._buf = buf  # keeps the buffer (and the views) alive
        self.in_chi_u[:] = self._chi_u0
        # --- estimators (issue 7): their estimates are chi_u and chi_u_dot every tick ---
        self.estimators: list[CoordinateEstimator] = build_estimators(
            c.task, c.uncertainty_names, tuple(s.name for s in c.states))
        self._twist = np.zeros(6)
        resumed = self.options.resume.estimates if self.options.resume else {}
        for est in self.estimators:
            if est.name in resumed:  # a resumed run goes on from the paused run's estimate
                est.kf.s, std = resumed[est.name]
                est.kf.p = std * std
            self.in_chi_u[est.index] = est.kf.s
        self._frame_estimates(list(enumerate(self.estimators)))
        # --- end estimators ---
        self.in_qmax[0] = c.task.robot.limits.max_joint_speed_rad_s
        # The signals ARE the tick's result buffers: no copy between controller and guards.
        self.signals = SignalBuffer(c.output_names, c.output_is_angle, y=self.out_y,
                                    f_y=self.out_fy, y_ref=self.in_yref,
                                    state_names=tuple(s.name for s in c.states),
                                    stored_names=stored_names(c.task))
        period = self.robot.control_period_s
        # The model files of snap(model="..."), read and checked (a positioned error if not).
        models = load_snap_models(c.task, period)
        self.exits = [StateExits(st, self.signals, period, models) for st in c.states]
        self.drivers = [SetpointDriver(st.varying, self.signals, period, self.in_yref,
                                       self.in_ff, self.in_fd) for st in c.states]
        # Learned approach profiles (runtime.profiles): fast to the model's edge, then slow.
        speeds = load_speed_profiles(c.task)
        index = {n: i for i, n in enumerate(c.output_names)}
        self.profiles = [ProfileDriver(speeds.get(st.name, ()), index, self.out_y, self.in_ff)
                         for st in c.states]
        self.stores = [StateStores(c.task.states.get(st.name), self.signals, period)
                       for st in c.states]
        exprs = [e for st in c.states for e in (*(t for t, _ in st.transitions), *st.fail_if,
                                                 *(v.expr for v in st.varying if v.expr))]
        exprs += [k.expr for s in c.task.states.values() for k in s.stores]
        self.rates = (RateTracker(self.out_y, self.signals.y_rate, period)
                      if reads_rate(exprs) else None)
        layout = TraceLayout(tp.n_joints, c.output_names, c.output_is_angle,
                             tuple(e.name for e in self.estimators),
                             self.signals.stored_names)
        self.trace = Trace(layout, tuple(s.name for s in c.states))
        # trace.json says which states run a task element (their visits say what ended it).
        elements = {n: s.run.element for n, s in c.task.states.items() if s.run is not None}
        if elements:
            self.trace.meta["elements"] = elements
        sl = self.trace.slices
        body = ("time", "state", "q", "p", "r", "wrench", "wrench_raw", "y", "f_y", "qdot",
                *(("estimates",) if self.estimators else ()))
        assert all(sl[a].stop == sl[b].start for a, b in itertools.pairwise(body)), \
            "the trace's groups time .. qdot (.. estimates) are adjacent"
        self._cols_body = slice(sl["time"].start, sl[body[-1]].stop)
        assert self._cols_body.stop - self._cols_body.start == self._frame.size
        self._cols_qdot = sl["qdot"]
        self._sl_stored = sl.get("stored")
        lim = c.task.robot.limits
        # Not declared, the raw signal is held to the filtered limit (never to none).
        self.safety = SafetyMonitor(
            max_force_n=lim.max_force_n, max_torque_nm=lim.max_torque_nm,
            max_raw_force_n=lim.raw_force_limit_n, max_raw_torque_nm=lim.raw_torque_limit_nm,
            wrench_raw=robot.wrench_raw, trace=self.trace, cols_q=sl["q"],
            joints=c.task.robot.joints, period_s=period)
        self._check_safety = self.safety.check  # bound once: one call a tick, no chain
        self.impact = ImpactCaps(c, robot, self._flange_velocity_of)
        n_max = int(self.options.max_episode_s / period) + 2
        self._tick_s = np.zeros(n_max) if self.options.timed else None
        self._n_ticks = 0

    # --- initialise ----------------------------------------------------------------------
    def initialise(self) -> None:
        """Converge the feature coordinates at the current pose and enter the initial state."""
        self._read()
        self.in_weight[:] = 0.0
        for _ in range(INITIAL_NEWTON_CALLS):
            self._eval()
            self.in_chi[:] = self.out_chi
        if self.rates is not None:
            self.rates.start()
        res = self.options.resume
        self.visits: list[StateVisit] = list(res.visits) if res else []
        names = self.signals.state_names
        for v in self.visits:  # a resumed run counts the entries before its pause
            if v.name in names:
                self.signals.entries[names.index(v.name)] += 1
        safety = self.safety
        safety.peak_force = res.peak_force_n if res else 0.0
        safety.peak_torque = res.peak_torque_nm if res else 0.0
        safety.peak_raw_force = res.peak_raw_force_n if res else 0.0
        safety.peak_raw_torque = res.peak_raw_torque_nm if res else 0.0
        self.status = Status.RUNNING
        self.abort: SafetyStop | None = None
        self.reason = ""
        first = self.compiled.state_index(res.state) if res else self.compiled.initial
        if self.options.router is not None:
            self.options.router.reset()
        self._enter(self.compiled.states[first], self.robot.time_s)
        if res is not None and self.status is Status.PAUSED:
            self.status = Status.RUNNING  # resuming at the state we paused on goes on

    def _read(self) -> None:
        r = self.robot
        # Slice assignment: the copy of np.copyto without its dispatch (a third of the cost).
        self.in_p[:] = r.flange_position()
        self._in_r33[:] = r.flange_rotation()  # row-major views: no reshape per tick
        self._in_jq6[:] = r.flange_jacobian()
        self.in_w[:] = r.wrench()

    def _enter(self, st: CompiledState, t_s: float) -> None:
        self.state = st
        self.t_entry = t_s
        self.signals.entries[st.index] += 1
        for keep in self.stores[st.index].entry:
            keep()
        self._row_entry = self.trace.n_rows
        self._frame_state[0] = st.index  # the trace's state column from now on
        law = st.law
        self.in_ff[:] = law.ff
        self.in_kp[:] = law.kp
        self.in_kf[:] = law.kf
        self.in_fd[:] = law.f_d
        self.in_weight[:] = law.weight
        self.signals.y_entry[:] = self.out_y
        self.in_yref[:] = np.where(law.ref_kind == REF_ENTRY, self.out_y + law.ref_value,
                                   law.ref_value)
        self.signals.clock[1] = 0.0
        self.driver = self.drivers[st.index]
        self._driving = bool(self.driver)  # once per state, not a __bool__ call per tick
        if self._driving:
            self.driver.update(0.0)
        # The estimators that update in this state (the others' estimates stand, and so do
        # the chi_u and chi_u_dot their last update wrote: no work per tick for them).
        self._estimating: list[tuple[int, CoordinateEstimator]] = [
            (k, e) for k, e in enumerate(self.estimators) if st.index in e.states]
        self.profile = self.profiles[st.index]
        self._profiling = bool(self.profile)  # once per state, as _driving
        if self._profiling:
            self.profile.enter()
        if self.impact.active:  # once per entry: the impact-speed caps (runtime.impact)
            self.impact.apply(st, self.in_ff, self.in_kf, self.in_fd)
        exits = self.exits[st.index]
        exits.enter()
        self._fire = exits.fire  # bound once per state: one call a tick (runtime.transitions)
        if st.final is not None:
            self.status = Status.SUCCEEDED if st.final == "success" else Status.FAILED
        elif self.options.stop_at == st.name:
            self.status = Status.PAUSED

    def _flange_velocity_of(self, i: int) -> np.ndarray:
        """The flange's linear velocity [m/s] per 1 m/s of output ``i`` alone, now: one
        evaluation of the tick with only that output's feed-forward (the next tick's
        evaluation overwrites what it leaves in the results)."""
        saved = self.in_ff.copy(), self.in_kp.copy(), self.in_kf.copy()
        self.in_ff[:] = 0.0
        self.in_kp[:] = 0.0
        self.in_kf[:] = 0.0
        self.in_ff[i] = _PROBE_SPEED_M_S
        self._eval()
        self.in_ff[:], self.in_kp[:], self.in_kf[:] = saved
        return np.asarray(self._in_jq6[:3] @ self.out_qdot / _PROBE_SPEED_M_S)

    def _leave(self, t_s: float, target: int, exit_text: str,
               readings: tuple[tuple[Any, float], ...], transition: int | None) -> None:
        for keep in self.stores[self.state.index].exit:  # as the transition fired
            keep()
        # A state that runs a task element says what ended it (dsl.elements.element_end).
        name = self.state.name
        run = self.compiled.task.states[name].run if name in self.compiled.task.states else None
        visit = StateVisit(name, self.t_entry, t_s, exit_text, readings,
                           run.element if run is not None else None,
                           element_end(self.compiled.task, name, transition))
        self.visits.append(visit)
        router = self.options.router
        if router is not None:  # a tree chooses its branches (runtime.tree)
            chosen = router.route(visit, self.compiled.states[target].name, self.trace,
                                  (self._row_entry, self.trace.n_rows))
            if chosen is not None:
                target = self.compiled.state_index(chosen)
            if router.failure is not None and not self.reason:
                self.reason = router.failure
        nxt = self.compiled.states[target]
        go_on = True
        if self.options.on_transition is not None:
            go_on = self.options.on_transition(visit, nxt.name) is not False
        self._enter(nxt, t_s)
        if not go_on and self.status is Status.RUNNING:
            self.status = Status.PAUSED
            self.reason = f"paused on entering '{nxt.name}'"
        if self.status is not Status.RUNNING and not self.reason:
            self.reason = f"entered '{nxt.name}' from '{visit.name}' on {exit_text}"
        self._eval()

    # --- update --------------------------------------------------------------------------
    def update(self) -> Status:
        """One control tick, then one control period of the robot. Returns the status."""
        if self._tick_s is not None:
            t0 = time.perf_counter()
            t_s = self.controller_tick()
            self._tick_s[self._n_ticks] = time.perf_counter() - t0
        else:
            t_s = self.controller_tick()
        self._n_ticks += 1
        if self.status is _RUNNING:
            try:
                self.robot.step()
            except SnapfitError as e:
                # The robot (or simulator) refused to go on: stop and say why.
                self._stop_for(t_s, "diverged", float("nan"), 0.0, "")
                self.reason = f"{self.reason} ({e})"
                self.robot.stop()
                return self.status
            if self.options.after_step is not None:
                self.options.after_step(self.robot.time_s)
            if t_s > self.options.max_episode_s:
                self.status = Status.FAILED
                self.reason = f"no final state within {self.options.max_episode_s:g} s"
        return self.status

    def controller_tick(self) -> float:
        """Everything of a tick but the robot's step: sensors to command and trace row.

        Returns the robot time [s] the tick ran at. ``assembly-run bench`` times this.
        """
        r = self.robot
        t_s = r.time_s
        # _read, inline: a call a tick saved
        self.in_p[:] = r.flange_position()
        self._in_r33[:] = r.flange_rotation()
        self._in_jq6[:] = r.flange_jacobian()
        self.in_w[:] = r.wrench()
        if self._estimating:
            self._estimate()
        clock = self.signals.clock
        clock[0] = t_s
        clock[1] = t_s - self.t_entry
        if self._driving:  # setpoints that change (runtime.setpoints), before the tick
            self.driver.update(clock.item(1))
        if self._profiling:  # a learned approach profile: fast, then slow past its edge
            self.profile.update()
        self._eval()
        self.in_chi[:] = self.out_chi
        if self.rates is not None:
            self.rates.update()
        # Safety (runtime.safety) from the magnitudes the tick computes (solver.controller's
        # ``monitor``: C is cheaper), then the state's exits (runtime.transitions).
        min_cos, force, torque, qdot_sq = self.out_monitor.tolist()
        breach = self._check_safety(min_cos, force, torque, qdot_sq)
        if breach is not None:
            self._stop_for(t_s, *breach)
        elif self.status is _RUNNING and (exit_ := self._fire()) is not None:
            self._leave(t_s, *exit_)
        # A pause commands what a running tick would: the state ``run --until`` saves (in
        # ``before_stop``, before the stop) is then the one the unpaused run goes on from.
        if self.status is _RUNNING or self.status is Status.PAUSED:
            if self._shaping is not None:  # joint limits, posture (runtime.joint_shaping)
                self._shaping.apply(self.out_qdot, r.joint_positions(), self._in_jq6,
                                    math.sqrt(qdot_sq))
            r.command_joint_velocities(self.out_qdot)
        else:
            r.stop()
        self._record(t_s)
        return t_s

    def _estimate(self) -> None:
        """Estimators (issue 7): the flange's measured twist in, chi_u and chi_u_dot out.
        Only those of this state (``_enter``): elsewhere an estimate stands."""
        index = self.state.index
        # The flange's measured twist, once for all of them.
        np.matmul(self._in_jq6, self.robot.joint_velocities(), out=self._twist)
        for _, est in self._estimating:
            est.tick(index, self._twist, self.robot.flange_rotation())
            self.in_chi_u[est.index] = est.kf.s
            self.in_chi_u_dot[est.index] = est.rate_m_s
        self._frame_estimates(self._estimating)

    def _frame_estimates(self, estimators: list[tuple[int, CoordinateEstimator]]) -> None:
        """The trace's estimate and std columns of ``estimators`` (each with its place in
        ``self.estimators``) after they changed: in the frame, which each row copies."""
        frame = self._frame_est
        for k, est in estimators:
            frame[2 * k] = est.kf.s
            frame[2 * k + 1] = est.kf.std

    def _stop_for(self, t_s: float, limit: str, measured: float, threshold: float, unit: str,
                  detail: str = "") -> None:
        self.abort = SafetyStop(limit, measured, threshold, unit, self.state.name, t_s, detail)
        self.status = Status.ABORTED
        self.reason = str(self.abort)
        self.visits.append(StateVisit(self.state.name, self.t_entry, t_s, f"safety stop: {limit}"))

    def _record(self, t_s: float) -> None:
        row = self.trace.next_row()
        r = self.robot
        # The groups time .. qdot are adjacent in the row (TraceLayout's order) and in the
        # frame (setup), which holds all but time, q and wrench_raw already.
        self._frame_time[0] = t_s
        self._frame_q[:] = r.joint_positions()
        self._frame_raw[:] = r.wrench_raw()
        row[self._cols_body] = self._frame
        if self.status is not _RUNNING and self.status is not Status.PAUSED:
            row[self._cols_qdot] = 0.0  # stopped: nothing is commanded (a pause commands)
        if self._sl_stored is not None:
            row[self._sl_stored] = self.signals.stored

    # --- terminate -----------------------------------------------------------------------
    def _last_exit(self) -> str:
        """What ended the last visit of a run that ended in a state (not by a safety stop)."""
        if self.state.final is not None:
            return "final"
        if self.status is Status.PAUSED:
            return "paused"
        # FAILED outside a final state: only the episode limit ends a run that way.
        return f"episode limit {self.options.max_episode_s:g} s"

    def terminate(self) -> RunResult:
        """Stop the robot and return the result."""
        if self.options.before_stop is not None:
            self.options.before_stop()
        self.robot.stop()
        t_end = self.robot.time_s
        visits = list(self.visits)
        if self.status in (Status.SUCCEEDED, Status.FAILED, Status.PAUSED):
            visits.append(StateVisit(self.state.name, self.t_entry, t_end, self._last_exit()))
        if self.status is Status.SUCCEEDED and not self.reason:
            self.reason = f"reached final state '{self.state.name}'"
        if self.status is Status.PAUSED and not self.reason:
            self.reason = f"paused on entering '{self.state.name}'"
        tick_s = self._tick_s[: self._n_ticks].copy() if self._tick_s is not None else None
        return RunResult(
            status=self.status,
            final_state=self.state.name if self.state.final else None,
            reason=self.reason,
            states=tuple(visits),
            cycle_time_s=t_end,
            peak_force_n=self.safety.peak_force,
            peak_torque_nm=self.safety.peak_torque,
            abort=self.abort,
            trace=self.trace,
            tick_s=tick_s,
            estimates={e.name: (e.kf.s, e.kf.std) for e in self.estimators},
            peak_raw_force_n=self.safety.peak_raw_force,
            peak_raw_torque_nm=self.safety.peak_raw_torque,
            stored=dict(zip(self.signals.stored_names, self.signals.stored.tolist(),
                            strict=True)),
            tree=self.options.router.summary() if self.options.router is not None else None,
            speed_caps=tuple(self.impact.applied.values()),
        )


def run(compiled: CompiledTask, robot: Robot, options: RunOptions | None = None,
        chi_u_initial: np.ndarray | None = None) -> RunResult:
    """Run ``compiled`` on ``robot`` until a final state, a pause, or a safety stop."""
    ex = Executor(compiled, robot, options or RunOptions(), chi_u_initial)
    ex.setup()
    ex.initialise()
    while ex.status is _RUNNING:
        ex.update()
    return ex.terminate()
