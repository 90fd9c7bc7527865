"""The ``frames`` and ``chains`` sections of a task: object frames and kinematic chains.

A chain closes the loop from a scene frame to the robot's flange through two feature
frames; its links are transforms (``translate``, ``rotate_zyx``, ``fixed``) whose
coordinates are the task's feature and uncertainty coordinates. The numbers (poses,
Jacobians) are the solver's (``solver/chain.py``); this module is the model only.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal, Union

from pydantic import Field

from dsl import units as u
from dsl.fields import Q
from dsl.node import Node


class FrameSpec(Node):
    """An object frame: where its pose comes from (``scene`` or ``robot``) and its name there.

    ``scene`` frames are the scene's NOMINAL poses (the runtime never sees the sampled truth);
    ``robot`` frames are sites of the robot model, measured through its kinematics.
    """

    source: Literal["scene", "robot"]
    ref: str


class AxisCoord(Node):
    """One translated axis of a ``translate`` link: ``coord`` moves along ``axis``."""

    axis: Literal["x", "y", "z"]
    coord: str
    sign: Literal[1, -1] = 1


class Translate(Node):
    """Translation along one to three axes of the current frame, one coordinate per axis."""

    kind: Literal["translate"] = "translate"
    axes: tuple[AxisCoord, ...]
    uncertain: bool = False


class RotateZYX(Node):
    """ZYX Euler rotation ``Rz(phi) Ry(theta) Rx(psi)``; singular at ``theta = +-90 deg``."""

    kind: Literal["rotate_zyx"] = "rotate_zyx"
    coords: tuple[str, str, str]
    uncertain: bool = False


class Fixed(Node):
    """A constant transform: translation [m], then rotation ``Rz(yaw) Ry(pitch) Rx(roll)``."""

    kind: Literal["fixed"] = "fixed"
    xyz_m: Annotated[tuple[float, float, float],
                     Q(u.LENGTH, "xyz", "a translation", least=-10.0, upto=10.0)] = (0.0, 0.0, 0.0)
    rpy_rad: Annotated[tuple[float, float, float],
                       Q(u.ANGLE, "rpy", "a rotation", least=-2 * math.pi,
                         upto=2 * math.pi)] = (0.0, 0.0, 0.0)


Transform = Annotated[Union[Translate, RotateZYX, Fixed], Field(discriminator="kind")]  # noqa: UP007


class Chain(Node):
    """A kinematic chain ``o1 -> f1 -> f2 -> o2`` closing the loop robot - object.

    ``o1_f1``, ``f1_f2`` and ``f2_o2`` are the three links, each a sequence of transforms
    applied left to right. Coordinates of ``uncertain`` transforms are uncertainty
    coordinates; all others are feature coordinates (6 in all for a 6-DOF chain).
    """

    o1: str
    f1: str
    f2: str
    o2: str
    o1_f1: tuple[Transform, ...]
    f1_f2: tuple[Transform, ...]
    f2_o2: tuple[Transform, ...]

    def transforms(self) -> tuple[Transform, ...]:
        return self.o1_f1 + self.f1_f2 + self.f2_o2

    def feature_coords(self) -> tuple[str, ...]:
        return tuple(c for t in self.transforms() if not getattr(t, "uncertain", False)
                     for c in _coords_of(t))

    def uncertainty_coords(self) -> tuple[str, ...]:
        return tuple(c for t in self.transforms() if getattr(t, "uncertain", False)
                     for c in _coords_of(t))


def _coords_of(t: Transform) -> tuple[str, ...]:
    if isinstance(t, Translate):
        return tuple(a.coord for a in t.axes)
    if isinstance(t, RotateZYX):
        return t.coords
    return ()


def coord_is_angle(chain: Chain, coord: str) -> bool:
    """True when ``coord`` is an Euler angle of ``chain`` (else it is a length)."""
    return any(isinstance(t, RotateZYX) and coord in t.coords for t in chain.transforms())
