"""What an element of a task sequence tree senses, as the tree's router reads it
(``runtime.tree``): the channels of its sensed series, the trace column each is read from,
the candidate features computed from them, and the two senses the router is handed (the
observation model's :class:`Classifier` and the kinematic :class:`PoseSense`)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Protocol

import numpy as np

from dsl.observation_model import STATISTICS

CHANNELS = ("Fy", "Fz", "Mtheta", "y", "z", "theta")
"""The sensed series an observation is made of: the forces along the outputs y, z, theta
[N, N m] and the peg's measured pose ``y``, ``z``, ``theta`` (the outputs, in the nominal
hole frame) [m, rad]. The height is what tells a Downward that stopped on the floor of the
slot from one that stopped on the top surface: their forces are alike. The side position
is what tells a slide that ended on the top left of the slot from one that ended on its
right: a finished slide feels the same on either side. The tilt is what tells a peg
wedged a few degrees over near the floor from one on it (docs/peg_tree.md)."""
POSITION_CHANNELS = ("y", "z", "theta")
"""The channels that are a measured output's value, not the force along it."""


def channel_column(channel: str) -> str:
    """The trace column a channel is read from: ``y_z`` for the output z, ``f_Fy`` for
    the force along y."""
    return f"y_{channel}" if channel in POSITION_CHANNELS else f"f_{channel}"


class Classifier(Protocol):
    """The observation model's classification: element name and its sensed series
    (channel -> samples over the element, SI) -> cluster label."""

    def __call__(self, element: str, series: Mapping[str, np.ndarray]) -> str: ...


class PoseSense(Protocol):
    """What the robot's kinematics say of the contact state (``snapfit.pose_sense``): it
    keeps the belief jointly with what the measured poses say of the part, from the last
    sample of each channel of an element (``end``: channel -> value, SI). One per run."""

    def reset(self) -> None:
        """Forget the run so far."""
        ...

    def update(self, prior: Mapping[str, float], moves: Mapping[str, Mapping[str, float]],
               end: Mapping[str, float],
               commit: bool = True) -> tuple[dict[str, float], float]:
        """The belief after an element from ``prior`` whose model move from each state is
        ``moves[state][next]`` (``P(label, next | state)``), measured at ``end``, and the
        share of the moved mass the pose allows (empty and 0 when it allows none)."""
        ...

    def restart(self, states: list[str], end: Mapping[str, float],
                held: Mapping[str, float] | None = None) -> dict[str, float]:
        """The belief over ``states`` from the pose alone (and what ``held``, the belief
        before, measured of the part's pose, where it allows any)."""
        ...

    def goal(self, end: Mapping[str, float], belief: Mapping[str, float]) -> bool | None:
        """The goal is sensed at the last element's end, the belief moved by it (None:
        nothing to judge by)."""
        ...


def features(series: Mapping[str, np.ndarray]) -> dict[str, float]:
    """Every candidate feature, named as the observation model names them: ``mean(Fy)``,
    ``std(Fy)``, ... (the population std) [N, N m]."""
    out: dict[str, float] = {}
    for ch, x in series.items():
        x = np.asarray(x, dtype=float)
        for stat in STATISTICS:
            value = (x.mean() if stat == "mean" else x.std()) if x.size else 0.0
            out[f"{stat}({ch})"] = float(value)
    return out


__all__ = ["CHANNELS", "POSITION_CHANNELS", "Classifier", "PoseSense", "channel_column",
           "features"]
