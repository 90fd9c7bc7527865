"""The fused control tick: measured pose and wrench in, joint velocities out.

One CasADi ``Function`` does, for every chain of the task: Newton steps that turn the
measured flange pose into feature coordinates ``chi_f``; the outputs ``y = h(chi_f)``;
the contact force felt along each output; each output's desired rate from its control
law; and the weighted damped least squares for the joint velocities, scaled to the joint
speed limit. Building the problem (:func:`build_tick`) and calling it are two steps, and
the built problem is inspectable (:class:`TickProblem`).

The control law is one affine form for every mode, with per-output parameters that the
runtime sets at each state entry (``solver.compile.StateLaw``, one per state)::

    ydot_d = ff + kp * (y_ref - y) + kf * (F_y - F_d)

position: kp = gain, y_ref = setpoint; velocity: ff = v; force: kf = gain, F_d =
setpoint; compliant: kf = gain, kp = gain * stiffness, y_ref = entry value. Rows with
weight 0 leave the output free.

Inputs (all float64 vectors; matrices row-major flattened):

====  ==============  =========================================================
 #    name            meaning
====  ==============  =========================================================
 0    p_w_o2          flange position in world [m] (3)
 1    r_w_o2          flange rotation in world, row-major (9)
 2    j_q             flange Jacobian in world, row-major (6 x n)
 3    chi_guess       feature coordinates of every chain, last tick's (6 k)
 4    chi_u           uncertainty coordinates, current estimate (n_u)
 5    chi_u_dot       their estimated rates (n_u)
 6    wrench          environment on tool, world axes, about the flange (6)
 7-12 ff kp y_ref kf   control-law parameters per output (n_out each)
      f_d weight
 13   qdot_max        joint speed limit [rad/s] (1)
====  ==============  =========================================================

Outputs: 0 ``chi_f`` (6 k), 1 ``y`` (n_out), 2 ``f_y`` (n_out), 3 ``qdot`` (n),
4 ``monitor`` (4): what the runtime's safety checks read every tick, computed here because
arithmetic in Python costs more than the whole of it in C: ``min_cos_theta`` (distance
from the ZYX singularity, 1 when there is none), the wrench's force and moment magnitudes
``|F|`` [N] and ``|M|`` [N m], and ``qdot . qdot`` (finite iff ``qdot`` is: it is scaled
to the speed limit, so it cannot overflow). Sums run left to right, as the same Python
expressions would, so the magnitudes are bit for bit the same.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from solver.chain import ChainExpr, newton_step
from solver.errors import SolverError

INPUT_NAMES = (
    "p_w_o2", "r_w_o2", "j_q", "chi_guess", "chi_u", "chi_u_dot", "wrench",
    "ff", "kp", "y_ref", "kf", "f_d", "weight", "qdot_max",
)
OUTPUT_NAMES = ("chi_f", "y", "f_y", "qdot", "monitor")
MONITOR_NAMES = ("min_cos_theta", "force_n", "torque_nm", "qdot_sq")
NEWTON_STEPS_PER_TICK = 2


@dataclass(frozen=True)
class TickProblem:
    """The built tick: the CasADi function and the sizes of its arguments."""

    function: ca.Function
    n_joints: int
    n_features: int
    """Feature coordinates ``chi_f`` of all chains together (6 a chain)."""
    n_uncertain: int
    """Uncertainty coordinates ``chi_u`` (the estimator's states among them)."""
    n_outputs: int
    native: ca.Function | None = None
    """The same function compiled to machine code (``solver.native``), when built."""
    backend_note: str = "CasADi VM"

    @property
    def input_sizes(self) -> tuple[int, ...]:
        """The length of each of ``function``'s inputs, in its argument order."""
        return tuple(int(self.function.numel_in(i)) for i in range(self.function.n_in()))

    @property
    def output_sizes(self) -> tuple[int, ...]:
        """The length of each of ``function``'s results, in their order."""
        return tuple(int(self.function.numel_out(i)) for i in range(self.function.n_out()))

    @property
    def callable(self) -> ca.Function:
        """What the runtime calls: the native function if there is one, else the SX one."""
        return self.native if self.native is not None else self.function


def _sum_sq(v: ca.SX) -> ca.SX:
    """``v . v``, summed left to right."""
    total = v[0] * v[0]
    for i in range(1, v.numel()):
        total = total + v[i] * v[i]
    return total


def _blockdiag_rot(r: np.ndarray) -> ca.DM:
    m = np.zeros((6, 6))
    m[0:3, 0:3] = r
    m[3:6, 3:6] = r
    return ca.DM(m)


def build_tick(
    chains: list[ChainExpr],
    world_o1: list[tuple[np.ndarray, np.ndarray]],
    outputs: ca.SX,
    n_joints: int,
    damping: float,
) -> TickProblem:
    """Build the fused tick function.

    chains: the symbolic chains, in task order; world_o1: the NOMINAL pose (position [m],
    rotation) of each chain's ``o1`` in world; outputs: the output expressions stacked,
    in terms of the chains' ``chi_f`` symbols; damping: the damped-least-squares lambda
    [dimensionless, on joint rates in rad/s].
    """
    if not chains:
        raise SolverError("tick", "a task needs at least one kinematic chain")
    n_out = outputs.numel()
    chi_f_all = ca.vertcat(*[c.chi_f for c in chains])
    n_f = chi_f_all.numel()
    n_u = sum(c.chi_u.numel() for c in chains)

    p_w_o2 = ca.SX.sym("p_w_o2", 3)
    r_w_o2_in = ca.SX.sym("r_w_o2", 9)
    r_w_o2 = ca.reshape(r_w_o2_in, 3, 3).T
    j_q_in = ca.SX.sym("j_q", 6 * n_joints)
    j_q = ca.reshape(j_q_in, n_joints, 6).T
    chi_guess = ca.SX.sym("chi_guess", n_f)
    chi_u = ca.SX.sym("chi_u", n_u)
    chi_u_dot = ca.SX.sym("chi_u_dot", n_u)
    wrench = ca.SX.sym("wrench", 6)
    ff, kp, y_ref, kf, f_d, weight = (
        ca.SX.sym(n, n_out) for n in ("ff", "kp", "y_ref", "kf", "f_d", "weight")
    )
    qdot_max = ca.SX.sym("qdot_max", 1)

    chi_parts: list[ca.SX] = []
    m_rows: list[ca.SX] = []  # chi_f_dot = M qdot - N chi_u_dot, per chain
    n_rows: list[ca.SX] = []
    f_chi_parts: list[ca.SX] = []
    cos_thetas: list[ca.SX] = [ca.SX(1.0)]
    subs_syms: list[ca.SX] = []
    subs_vals: list[ca.SX] = []
    off_f = 0
    off_u = 0
    for ce, (p_o1, r_o1) in zip(chains, world_o1, strict=True):
        nf, nu = ce.chi_f.numel(), ce.chi_u.numel()
        if nf != 6:
            raise SolverError("chain", f"chain '{ce.name}' has {nf} feature coordinates, not 6")
        r_o1_w = ca.DM(np.asarray(r_o1).T)
        p_meas = r_o1_w @ (p_w_o2 - ca.DM(np.asarray(p_o1)))
        r_meas = r_o1_w @ r_w_o2
        cu = chi_u[off_u:off_u + nu]
        chi = chi_guess[off_f:off_f + 6]
        for _ in range(NEWTON_STEPS_PER_TICK):
            chi = newton_step(ce, r_meas, p_meas, chi, cu)
        syms = ca.vertcat(ce.chi_f, ce.chi_u)
        vals = ca.vertcat(chi, cu)
        j_f = ca.substitute(ce.j_f, syms, vals)
        j_u = ca.substitute(ce.j_u, syms, vals)
        rot = _blockdiag_rot(np.asarray(r_o1).T)
        j_q_o1 = rot @ j_q
        w_o1 = rot @ wrench
        m_rows.append(ca.solve(j_f, j_q_o1))
        n_rows.append(ca.solve(j_f, j_u) if nu else ca.SX.zeros(6, 0))
        f_chi_parts.append(j_f.T @ w_o1)
        for th in ce.thetas:
            cos_thetas.append(ca.fabs(ca.cos(ca.substitute(th, syms, vals))))
        chi_parts.append(chi)
        subs_syms.append(ce.chi_f)
        subs_vals.append(chi)
        off_f += 6
        off_u += nu

    chi_all = ca.vertcat(*chi_parts)
    sym_all = ca.vertcat(*subs_syms)
    y = ca.substitute(outputs, sym_all, chi_all)
    h = ca.substitute(ca.jacobian(outputs, chi_f_all), sym_all, chi_all)
    m_all = ca.vertcat(*m_rows)
    f_chi = ca.vertcat(*f_chi_parts)
    # Force felt along each output: the least-norm generalized force dual to y.
    f_y = ca.solve(h @ h.T + 1e-12 * ca.SX.eye(n_out), h @ f_chi)

    n_mat = ca.SX.zeros(n_f, n_u)
    r0 = 0
    c0 = 0
    for blk in n_rows:
        n_mat[r0:r0 + 6, c0:c0 + blk.shape[1]] = blk
        r0 += 6
        c0 += blk.shape[1]
    ydot_d = ff + kp * (y_ref - y) + kf * (f_y - f_d)
    a = h @ m_all
    b = ydot_d + h @ (n_mat @ chi_u_dot) if n_u else ydot_d
    w = ca.diag(weight)
    lhs = a.T @ w @ a + damping * ca.SX.eye(n_joints)
    qdot = ca.solve(lhs, a.T @ w @ b)
    peak = ca.mmax(ca.fabs(qdot))
    qdot = qdot * ca.fmin(1.0, qdot_max / ca.fmax(peak, 1e-12))
    min_cos = cos_thetas[0]
    for c in cos_thetas[1:]:
        min_cos = ca.fmin(min_cos, c)

    inputs = [p_w_o2, r_w_o2_in, j_q_in, chi_guess, chi_u, chi_u_dot, wrench,
              ff, kp, y_ref, kf, f_d, weight, qdot_max]
    # Common subexpressions merged once across all outputs: the Newton steps, J_f and the
    # substitutions rebuild the same sines and products; merged, 85 trig calls become 18
    # and the instructions drop by ~15 %. Each merged node is the same operation on the
    # same operands, so every value is bit for bit what the unmerged graph gives.
    monitor = ca.vertcat(min_cos, ca.sqrt(_sum_sq(wrench[0:3])), ca.sqrt(_sum_sq(wrench[3:6])),
                         _sum_sq(qdot))
    results = ca.cse([chi_all, y, f_y, qdot, monitor])
    fn = ca.Function("tick", inputs, results, list(INPUT_NAMES), list(OUTPUT_NAMES))
    return TickProblem(
        function=fn,
        n_joints=n_joints,
        n_features=n_f,
        n_uncertain=n_u,
        n_outputs=n_out,
    )
