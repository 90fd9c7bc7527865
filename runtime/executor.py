"""The state-machine executor: runs a compiled task against anything that is a ``Robot``.

Lifecycle (each hook runs once, in this order, except ``update`` which runs every tick):

``setup``       bind the tick function to preallocated buffers, compile every condition
                into closures. Costly; never during motion.
``initialise``  read the robot once, converge the feature coordinates from the measured
                flange pose, enter the initial state.
``update``      one control tick (docs/architecture.md, "The control tick"): read
                sensors -> (estimators) -> controller outputs and forces -> safety ->
                detectors and conditions -> switch state (the tick again, with the new
                state's law) -> command -> trace. Returns a
                :class:`~runtime.run_result.Status`.
``terminate``   stop the robot and freeze the result.

:func:`run` drives the whole lifecycle and returns a :class:`~runtime.run_result.RunResult`
(its choices: :class:`~runtime.run_options.RunOptions`). The executor is the state machine
and the loop; the parts it drives are modules of their own: the tick's buffers and its
start-up evaluations (``runtime.tick_buffers``), the estimators (``runtime.estimation``),
a state's exits (``runtime.transitions``), the safety limits (``runtime.safety``). Each is
bound once in ``setup``, so a tick makes one call into each and follows no attribute chain.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from dsl.elements import element_end
from dsl.errors import SnapfitError
from runtime.estimation import Estimation
from runtime.estimator import build_estimators
from runtime.impact import ImpactCaps
from runtime.joint_shaping import JointShaping
from runtime.motion import RateTracker, reads_rate
from runtime.profiles import ProfileDriver, load_speed_profiles
from runtime.robot import Robot, WritesReadings
from runtime.run_options import RunOptions
from runtime.run_result import RunResult, Status
from runtime.safety import SafetyMonitor
from runtime.setpoints import SetpointDriver
from runtime.signal_buffer import SignalBuffer
from runtime.snap_models import load_snap_models
from runtime.stores import StateStores, stored_names
from runtime.tick_buffers import TickBuffers
from runtime.trace import SafetyStop, StateVisit, Trace, TraceLayout
from runtime.transitions import StateExits
from solver.compile import REF_ENTRY, CompiledState, CompiledTask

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
        tick = self.tick = TickBuffers(tp, len(c.task.estimators))
        # What the loop reads every tick, bound once as the executor's own: no chain a tick.
        self.in_p, self.in_w, self.in_chi = tick.in_p, tick.in_w, tick.in_chi
        self._in_r33, self._in_jq6, self._eval = tick.in_r33, tick.in_jq6, tick.eval
        self.out_chi, self.out_qdot = tick.out_chi, tick.out_qdot
        self.out_monitor = tick.out_monitor
        self._frame, self._frame_time = tick.frame, tick.frame_time
        self._frame_q, self._frame_raw = tick.frame_q, tick.frame_raw
        # The robot's joint limits are kept and, if it is redundant, a posture towards
        # where it starts (runtime.joint_shaping); an arm without either needs no shaping.
        robot = self.robot
        # A robot that writes its readings into the tick's inputs needs no copy a tick
        # (runtime.robot.WritesReadings); the others are read by the copies of the tick.
        self._copy_readings = True
        if isinstance(robot, WritesReadings):
            robot.write_readings_into(self.in_p, self._in_r33, self._in_jq6, self.in_w)
            self._copy_readings = False
        lo, hi = robot.joint_limits()
        self._shaping: JointShaping | None = JointShaping(
            lo, hi, robot.joint_positions().copy(), robot.control_period_s)
        if not self._shaping.needed:
            self._shaping = None
        tick.in_chi_u[:] = self._chi_u0
        # Estimators (issue 7): their estimates are chi_u and chi_u_dot (runtime.estimation).
        self.estimators = build_estimators(c.task, c.uncertainty_names,
                                           tuple(s.name for s in c.states))
        self.estimation = Estimation(
            self.estimators, tick.in_chi_u, tick.in_chi_u_dot, tick.frame_est, tick.in_jq6,
            robot.joint_velocities, robot.flange_rotation,
            self.options.resume.estimates if self.options.resume else {})
        self._estimate = self.estimation.tick  # bound once: one call a tick, no chain
        tick.in_qmax[0] = c.task.robot.limits.max_joint_speed_rad_s
        # The signals ARE the tick's result buffers: no copy between controller and guards.
        self.signals = SignalBuffer(c.output_names, c.output_is_angle, y=tick.out_y,
                                    f_y=tick.out_fy, y_ref=tick.in_yref,
                                    state_names=tuple(s.name for s in c.states),
                                    stored_names=stored_names(c.task))
        period = self.robot.control_period_s
        # The model files of snap(model="..."), read and checked (a positioned error if not).
        models = load_snap_models(c.task, period)
        self.exits = [StateExits(st, self.signals, period, models) for st in c.states]
        self.drivers = [SetpointDriver(st.varying, self.signals, period, tick.in_yref,
                                       tick.in_ff, tick.in_fd) for st in c.states]
        # Learned approach profiles (runtime.profiles): fast to the model's edge, then slow.
        speeds = load_speed_profiles(c.task)
        index = {n: i for i, n in enumerate(c.output_names)}
        self.profiles = [ProfileDriver(speeds.get(st.name, ()), index, tick.out_y, tick.in_ff)
                         for st in c.states]
        self.stores = [StateStores(c.task.states.get(st.name), self.signals, period)
                       for st in c.states]
        exprs = [e for st in c.states for e in (*(t for t, _ in st.transitions), *st.fail_if,
                                                 *(v.expr for v in st.varying if v.expr))]
        exprs += [k.expr for s in c.task.states.values() for k in s.stores]
        self.rates = (RateTracker(tick.out_y, self.signals.y_rate, period)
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
        self._cols_body = tick.body_columns(sl)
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
        self.impact = ImpactCaps(c, robot, tick.flange_velocity_of)
        n_max = int(self.options.max_episode_s / period) + 2
        self._tick_s = np.zeros(n_max) if self.options.timed else None
        self._n_ticks = 0

    # --- initialise ----------------------------------------------------------------------
    def initialise(self) -> None:
        """Converge the feature coordinates at the current pose and enter the initial state."""
        self.tick.read(self.robot)
        self.tick.converge()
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

    def _enter(self, st: CompiledState, t_s: float) -> None:
        self.state = st
        self.t_entry = t_s
        self.signals.entries[st.index] += 1
        for keep in self.stores[st.index].entry:
            keep()
        self._row_entry = self.trace.n_rows
        tick = self.tick
        tick.frame_state[0] = st.index  # the trace's state column from now on
        law = st.law
        tick.in_ff[:] = law.ff
        tick.in_kp[:] = law.kp
        tick.in_kf[:] = law.kf
        tick.in_fd[:] = law.f_d
        tick.in_weight[:] = law.weight
        self.signals.y_entry[:] = tick.out_y
        tick.in_yref[:] = np.where(law.ref_kind == REF_ENTRY, tick.out_y + law.ref_value,
                                   law.ref_value)
        self.signals.clock[1] = 0.0
        self.driver = self.drivers[st.index]
        self._driving = bool(self.driver)  # once per state, not a __bool__ call per tick
        if self._driving:
            self.driver.update(0.0)
        self._estimating = self.estimation.enter(st.index)  # any estimator updating here
        self.profile = self.profiles[st.index]
        self._profiling = bool(self.profile)  # once per state, as _driving
        if self._profiling:
            self.profile.enter()
        if self.impact.active:  # once per entry: the impact-speed caps (runtime.impact)
            self.impact.apply(st, tick.in_ff, tick.in_kf, tick.in_fd,
                              self.profile.fast_now() if self._profiling else None)
        exits = self.exits[st.index]
        exits.enter()
        self._fire = exits.fire  # bound once per state: one call a tick (runtime.transitions)
        if st.final is not None:
            self.status = Status.SUCCEEDED if st.final == "success" else Status.FAILED
        elif self.options.stop_at == st.name:
            self.status = Status.PAUSED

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
        if self._copy_readings:  # TickBuffers.read, inline: a call a tick saved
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
        # frame (runtime.tick_buffers), which holds all but time, q and wrench_raw already.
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
