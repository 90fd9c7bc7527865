"""``compile_task``: a validated :class:`dsl.model.Task` -> a numeric :class:`CompiledTask`.

The compiled task holds the fused tick function and, per state, the numeric parameters of
every output's control law, resolved against the defaults table. Transition conditions stay
as typed ASTs: the runtime compiles them into closures once, before the run.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

import casadi as ca
import numpy as np

from dsl import control_modes as cm
from dsl.chains import coord_is_angle
from dsl.expression_tree import Expr, ExprNode, Name
from dsl.model import Task
from dsl.robots import FLANGE_ROLE
from solver.chain import build_chain
from solver.controller import TickProblem, build_tick
from solver.errors import SolverError
from solver.native import native_tick
from solver.outputs import output_expr
from solver.varying import VaryingSetpoint, varying_setpoints

FramePose = tuple[np.ndarray, np.ndarray]

# How each output's reference is set at state entry.
REF_SETPOINT = 0  # y_ref = the setpoint (absolute position)
REF_ENTRY = 1  # y_ref = the output's value at entry (+ offset for relative moves)


@dataclass(frozen=True)
class StateLaw:
    """Numeric control-law parameters of one state, one entry per output (SI units)."""

    ff: np.ndarray
    kp: np.ndarray
    kf: np.ndarray
    f_d: np.ndarray
    weight: np.ndarray
    ref_kind: np.ndarray
    ref_value: np.ndarray


@dataclass(frozen=True)
class CompiledState:
    """A state with its law and exits, states referred to by index."""

    name: str
    index: int
    law: StateLaw
    transitions: tuple[tuple[Expr, int], ...]
    timeout_s: float | None
    timeout_target: int | None
    fail_if: tuple[Expr, ...]
    on_failure: int | None
    final: str | None  # "success" / "failure" for final states
    varying: tuple[VaryingSetpoint, ...] = ()
    """Setpoints the runtime recomputes every tick (solver.varying)."""


@dataclass(frozen=True)
class CompiledTask:
    """Everything a run needs, numeric: the tick, the states, the output table."""

    task: Task
    tick: TickProblem
    output_names: tuple[str, ...]
    output_is_angle: tuple[bool, ...]
    feature_names: tuple[str, ...]
    uncertainty_names: tuple[str, ...]
    states: tuple[CompiledState, ...]
    initial: int
    compile_s: float

    def state_index(self, name: str) -> int:
        for s in self.states:
            if s.name == name:
                return s.index
        raise SolverError("state", f"unknown state '{name}'")


def _names(expr: Expr) -> set[str]:
    """Every name an expression mentions."""
    if isinstance(expr, Name):
        return {expr.id}
    found: set[str] = set()
    for value in expr.__dict__.values():
        items = value if isinstance(value, tuple) else (value,)
        for item in items:
            if isinstance(item, ExprNode):
                found |= _names(item)  # type: ignore[arg-type]
    return found


def _given(gain: float | None, default: float) -> float:
    """The constraint's own gain, or the defaults table's when it names none."""
    return default if gain is None else gain


def _law(task: Task, constraints: Mapping[str, cm.Constraint], outputs: tuple[str, ...],
         is_angle: tuple[bool, ...]) -> StateLaw:
    n = len(outputs)
    arr = {k: np.zeros(n) for k in ("ff", "kp", "kf", "f_d", "weight", "ref_kind", "ref_value")}
    d = task.defaults
    for i, name in enumerate(outputs):
        c = constraints.get(name)
        if c is None:
            continue  # free output: weight 0
        arr["weight"][i] = 1.0
        force_gain = d.torque_gain_rad_per_s_nm if is_angle[i] else d.force_gain_m_per_s_n
        if isinstance(c, cm.PositionMode):
            arr["kp"][i] = _given(c.gain_per_s, d.position_gain_per_s)
            arr["ref_kind"][i] = REF_ENTRY if c.relative else REF_SETPOINT
            arr["ref_value"][i] = c.setpoint_si
        elif isinstance(c, cm.HoldMode):
            arr["kp"][i] = _given(c.gain_per_s, d.position_gain_per_s)
            arr["ref_kind"][i] = REF_ENTRY
        elif isinstance(c, cm.VelocityMode):
            arr["ff"][i] = c.velocity_si
        elif isinstance(c, cm.ForceMode):
            arr["kf"][i] = _given(c.gain_si, force_gain)
            arr["f_d"][i] = c.setpoint_si
        elif isinstance(c, cm.CompliantMode):
            gain = _given(c.gain_si, force_gain)
            arr["kf"][i] = gain
            arr["kp"][i] = gain * c.stiffness_si
            arr["ref_kind"][i] = REF_ENTRY
        elif isinstance(c, cm.SpiralMode | cm.WiggleMode):
            # Position control around the entry value; the runtime moves y_ref and ff.
            rows = [i, outputs.index(c.partner)] if isinstance(c, cm.SpiralMode) else [i]
            for r in rows:
                arr["weight"][r] = 1.0
                arr["kp"][r] = _given(c.gain_per_s, d.position_gain_per_s)
                arr["ref_kind"][r] = REF_ENTRY
    return StateLaw(**arr)


def _check_independent(names: tuple[str, ...], exprs: list[ca.SX], chi_f: ca.SX) -> None:
    """Outputs that are functions of each other cannot all be controlled: say so.

    The rank of dy/dchi_f is taken at a few seeded random points; outputs are dependent
    only if it is short of their number at every one of them.
    """
    h = ca.Function("h", [chi_f], [ca.jacobian(ca.vertcat(*exprs), chi_f)])
    rng = np.random.default_rng(0)
    ranks = [int(np.linalg.matrix_rank(np.array(h(rng.uniform(-0.5, 0.5, chi_f.numel()))),
                                       tol=1e-9)) for _ in range(3)]
    if max(ranks) < len(names):
        raise SolverError("outputs", f"the outputs {', '.join(names)} are not independent "
                          f"(rank {max(ranks)} of {len(names)}): one is a function of the "
                          "others, so no motion can set them all")


def compile_task(task: Task, scene_frames: Mapping[str, FramePose],
                 tick_backend: Literal["native", "vm"] = "native") -> CompiledTask:
    """Compile a task against the NOMINAL poses of the scene's frames.

    scene_frames: for each scene frame name, its nominal (position [m], rotation) in world.
    tick_backend: ``native`` builds the tick as C (cached; falls back to the VM, saying so in
    ``tick.backend_note``, where no compiler works); ``vm`` keeps CasADi's SX interpreter.
    Raises :class:`SolverError` when a chain cannot be compiled (an ``o1`` that is not a
    scene frame, an ``o2`` that is not the robot's flange, a missing scene frame).
    """
    t0 = time.perf_counter()
    chains = []
    world_o1 = []
    for name, chain in task.chains.items():
        o1 = task.frames[chain.o1]
        o2 = task.frames[chain.o2]
        if o1.source != "scene":
            raise SolverError("chain", f"chain '{name}': o1 '{chain.o1}' must be a scene frame")
        if o2.source != "robot" or o2.ref not in (task.robot.flange, FLANGE_ROLE):
            raise SolverError(
                "chain", f"chain '{name}': o2 '{chain.o2}' must be the robot's flange "
                f"'{task.robot.flange}'")
        if o1.ref not in scene_frames:
            known = ", ".join(sorted(scene_frames))
            raise SolverError("chain", f"scene has no frame '{o1.ref}'; it has {known}")
        chains.append(build_chain(name, chain))
        world_o1.append(scene_frames[o1.ref])
    symbols: dict[str, ca.SX] = {}
    is_angle_coord: dict[str, bool] = {}
    for ce, chain in zip(chains, task.chains.values(), strict=True):
        for i, n in enumerate(ce.feature_names):
            symbols[n] = ce.chi_f[i]
            is_angle_coord[n] = coord_is_angle(chain, n)
    output_names = tuple(task.outputs)
    exprs = [output_expr(o.expr, symbols) for o in task.outputs.values()]
    is_angle = tuple(any(is_angle_coord.get(n, False) for n in _names(o.expr))
                     for o in task.outputs.values())
    _check_independent(output_names, exprs, ca.vertcat(*[c.chi_f for c in chains]))
    tick = build_tick(chains, world_o1, ca.vertcat(*exprs), len(task.robot.joints),
                      task.defaults.damping)
    if tick_backend == "native":
        native, note = native_tick(tick.function)
        tick = dataclasses.replace(tick, native=native, backend_note=note)
    # Final states need no definition in the file: they end the run.
    names = list(task.states) + [f for f in task.final if f not in task.states]
    index = {n: i for i, n in enumerate(names)}
    states = []
    for i, (name, st) in enumerate(task.states.items()):
        states.append(CompiledState(
            name=name,
            index=i,
            law=_law(task, st.constraints, output_names, is_angle),
            transitions=tuple((t.condition, index[t.target]) for t in st.transitions),
            timeout_s=st.timeout.after_s if st.timeout else None,
            timeout_target=index[st.timeout.target] if st.timeout else None,
            fail_if=st.fail_if,
            on_failure=index[st.on_failure] if st.on_failure else None,
            final=task.final.get(name),
            varying=varying_setpoints(st.constraints, output_names),
        ))
    for fname in names[len(task.states):]:
        states.append(CompiledState(
            name=fname, index=index[fname], law=_law(task, {}, output_names, is_angle),
            transitions=(), timeout_s=None, timeout_target=None, fail_if=(),
            on_failure=None, final=task.final[fname],
        ))
    return CompiledTask(
        task=task,
        tick=tick,
        output_names=output_names,
        output_is_angle=is_angle,
        feature_names=tuple(n for c in chains for n in c.feature_names),
        uncertainty_names=tuple(n for c in chains for n in c.uncertainty_names),
        states=tuple(states),
        initial=index[task.initial],
        compile_s=time.perf_counter() - t0,
    )
