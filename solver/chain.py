"""A kinematic chain ``o1 -> f1 -> f2 -> o2`` compiled to CasADi expressions.

For the chain's feature coordinates ``chi_f`` and uncertainty coordinates ``chi_u`` this
builds the pose of ``o2`` in ``o1`` and its Jacobians ``J_f = d twist / d chi_f`` and
``J_u = d twist / d chi_u``. The twist is the velocity of ``o2`` relative to ``o1``:
rows 0-2 the linear velocity of the ``o2`` origin, rows 3-5 the angular velocity, both in
``o1`` axes, so that the loop closure reads ``J_q qdot = J_f chi_f_dot + J_u chi_u_dot``
once ``J_q`` is expressed in ``o1`` axes too.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from dsl.chains import Chain, Fixed, RotateZYX, Transform, Translate
from solver.transforms import Pose, compose, identity_pose, rot_zyx, vee

_AXIS = {"x": 0, "y": 1, "z": 2}


@dataclass(frozen=True)
class ChainExpr:
    """The symbolic chain: symbols, the pose of o2 in o1 and both Jacobians.

    ``chi_f`` (6x1) and ``chi_u`` (n_u x 1) are the symbols, in the order of
    ``feature_names`` and ``uncertainty_names``; ``rotation`` and ``position`` the pose of
    ``o2`` in ``o1``; ``j_f`` (6x6) and ``j_u`` (6 x n_u) the Jacobians [m, rad -> m/s, rad/s
    per unit rate]; ``thetas`` the pitch angles of its ZYX rotations (for the singularity).
    """

    name: str
    feature_names: tuple[str, ...]
    uncertainty_names: tuple[str, ...]
    chi_f: ca.SX
    chi_u: ca.SX
    rotation: ca.SX
    position: ca.SX
    j_f: ca.SX
    j_u: ca.SX
    thetas: tuple[ca.SX, ...]


def _transform_pose(t: Transform, symbols: dict[str, ca.SX]) -> Pose:
    if isinstance(t, Translate):
        p = ca.SX.zeros(3, 1)
        for a in t.axes:
            p[_AXIS[a.axis]] = a.sign * symbols[a.coord]
        return ca.SX.eye(3), p
    if isinstance(t, RotateZYX):
        yaw, pitch, roll = (symbols[c] for c in t.coords)
        return rot_zyx(yaw, pitch, roll), ca.SX.zeros(3, 1)
    assert isinstance(t, Fixed)
    fixed_roll, fixed_pitch, fixed_yaw = t.rpy_rad
    return rot_zyx(fixed_yaw, fixed_pitch, fixed_roll), ca.SX(ca.DM(t.xyz_m))


def twist_jacobian(rotation: ca.SX, position: ca.SX, coords: ca.SX) -> ca.SX:
    """6 x n Jacobian of the twist of a pose ``(rotation, position)`` w.r.t. ``coords``.

    Linear rows: d position / d coords. Angular rows: ``vee(dR/dc_i R^T)``, the angular
    velocity per unit rate of ``c_i``, in the parent's axes.
    """
    n = coords.numel()
    j = ca.SX.zeros(6, n)
    if n == 0:
        return j
    j[0:3, :] = ca.jacobian(position, coords)
    for i in range(n):
        d_r = ca.jacobian(ca.vec(rotation), coords[i])
        j[3:6, i] = vee(ca.reshape(d_r, 3, 3) @ rotation.T)
    return j


def build_chain(name: str, chain: Chain) -> ChainExpr:
    """Build the symbolic chain of a task-model :class:`Chain`."""
    feature_names = chain.feature_coords()
    uncertainty_names = chain.uncertainty_coords()
    chi_f = ca.SX.sym(f"{name}_chi_f", len(feature_names))
    chi_u = ca.SX.sym(f"{name}_chi_u", len(uncertainty_names))
    symbols = {n: chi_f[i] for i, n in enumerate(feature_names)}
    symbols.update({n: chi_u[i] for i, n in enumerate(uncertainty_names)})
    pose = identity_pose()
    thetas: list[ca.SX] = []
    for t in chain.transforms():
        pose = compose(pose, _transform_pose(t, symbols))
        if isinstance(t, RotateZYX) and not t.uncertain:
            thetas.append(symbols[t.coords[1]])
    rotation, position = pose
    return ChainExpr(
        name=name,
        feature_names=feature_names,
        uncertainty_names=uncertainty_names,
        chi_f=chi_f,
        chi_u=chi_u,
        rotation=rotation,
        position=position,
        j_f=twist_jacobian(rotation, position, chi_f),
        j_u=twist_jacobian(rotation, position, chi_u),
        thetas=tuple(thetas),
    )


def chain_functions(ce: ChainExpr) -> dict[str, ca.Function]:
    """Plain CasADi functions of a chain (for tests and tools, not for the tick)."""
    args = [ce.chi_f, ce.chi_u]
    return {
        "pose": ca.Function(f"{ce.name}_pose", args, [ce.rotation, ce.position]),
        "j_f": ca.Function(f"{ce.name}_j_f", args, [ce.j_f]),
        "j_u": ca.Function(f"{ce.name}_j_u", args, [ce.j_u]),
    }


def newton_step(ce: ChainExpr, r_meas: ca.SX, p_meas: ca.SX, chi_guess: ca.SX,
                chi_u: ca.SX) -> ca.SX:
    """One Newton step of ``chi_f`` towards the measured pose of o2 in o1.

    The residual is the twist that carries the chain's pose at ``chi_guess`` onto the
    measured pose; its Jacobian with respect to ``chi_f`` is ``J_f``. Warm-started from the
    previous tick, two steps converge to machine precision.
    """
    subs = ca.substitute
    syms = ca.vertcat(ce.chi_f, ce.chi_u)
    vals = ca.vertcat(chi_guess, chi_u)
    r = subs(ce.rotation, syms, vals)
    p = subs(ce.position, syms, vals)
    j = subs(ce.j_f, syms, vals)
    residual = ca.vertcat(p_meas - p, vee(r_meas @ r.T))
    return chi_guess + ca.solve(j, residual)
