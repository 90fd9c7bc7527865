"""Rigid-body transforms as CasADi SX expressions (rotation matrices, ZYX Euler, vee).

Poses are ``(R, p)`` pairs: a 3x3 rotation and a 3-vector, the pose of a child frame in
its parent. Everything here is symbolic, built once at compile time, never per tick.
"""

from __future__ import annotations

import casadi as ca

Pose = tuple[ca.SX, ca.SX]


def rot_x(a: ca.SX | float) -> ca.SX:
    """Rotation about x by ``a`` [rad]."""
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, c, -s), ca.horzcat(0, s, c))


def rot_y(a: ca.SX | float) -> ca.SX:
    """Rotation about y by ``a`` [rad]."""
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))


def rot_z(a: ca.SX | float) -> ca.SX:
    """Rotation about z by ``a`` [rad]."""
    c, s = ca.cos(a), ca.sin(a)
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


def rot_zyx(yaw: ca.SX | float, pitch: ca.SX | float, roll: ca.SX | float) -> ca.SX:
    """``Rz(yaw) Ry(pitch) Rx(roll)``: the ZYX Euler convention of the task model."""
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


def identity_pose() -> Pose:
    return ca.SX.eye(3), ca.SX.zeros(3, 1)


def compose(a: Pose, b: Pose) -> Pose:
    """Pose of frame c in frame a, given b = pose of c in the frame whose pose in a is ``a``."""
    ra, pa = a
    rb, pb = b
    return ra @ rb, pa + ra @ pb


def vee(m: ca.SX) -> ca.SX:
    """The 3-vector of the skew-symmetric part of ``m``: ``vee([w]x) = w``."""
    return 0.5 * ca.vertcat(m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1])


def rotation_error(r_target: ca.SX, r: ca.SX) -> ca.SX:
    """Rotation vector (small-angle) that turns ``r`` into ``r_target``, in parent axes.

    Exact direction, ``sin(angle)`` magnitude: zero if and only if the rotations agree
    (for errors below 90 deg), which is all a Newton iteration needs.
    """
    return vee(r_target @ r.T)
