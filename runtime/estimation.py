"""A run's estimators at work: their estimates are the tick's ``chi_u`` and ``chi_u_dot``.

Each estimator (runtime.estimator) updates in the states that name it, from the flange's
measured twist; elsewhere its estimate stands, and so do the ``chi_u`` and ``chi_u_dot``
its last update wrote (no work per tick for it). After each update the trace frame's
estimate and std columns are written (runtime.tick_buffers).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import InitVar, dataclass, field

import numpy as np

from runtime.estimator import CoordinateEstimator


@dataclass(eq=False)
class Estimation:
    """``estimators`` writing ``chi_u``, ``chi_u_dot`` and the frame's ``frame_est`` [m,
    m/s]; the twist is ``jq6`` (the flange Jacobian's buffer) times ``joint_velocities()``,
    the rotation ``flange_rotation()`` (the robot's; both bound once: no attribute chain per
    tick). ``resumed``: each estimator's estimate and std [m] when a resumed run paused
    (``Resume.estimates``)."""

    estimators: list[CoordinateEstimator]
    chi_u: np.ndarray
    chi_u_dot: np.ndarray
    frame_est: np.ndarray
    jq6: np.ndarray
    joint_velocities: Callable[[], np.ndarray]
    flange_rotation: Callable[[], np.ndarray]
    resumed: InitVar[Mapping[str, tuple[float, float]]]
    _twist: np.ndarray = field(init=False, repr=False)
    _state: int = field(init=False, default=-1)
    _active: list[tuple[int, CoordinateEstimator]] = field(init=False, default_factory=list)

    def __post_init__(self, resumed: Mapping[str, tuple[float, float]]) -> None:
        self._twist = np.zeros(6)
        for est in self.estimators:
            if est.name in resumed:  # a resumed run goes on from the paused run's estimate
                est.kf.s, std = resumed[est.name]
                est.kf.p = std * std
            self.chi_u[est.index] = est.kf.s
        self._write_frame(list(enumerate(self.estimators)))

    def enter(self, state: int) -> bool:
        """On entering state ``state`` (its index): whether any estimator updates there."""
        self._state = state
        self._active = [(k, e) for k, e in enumerate(self.estimators) if state in e.states]
        return bool(self._active)

    def tick(self) -> None:
        """One update of the estimators of this state: the flange's twist in, chi_u out."""
        index = self._state
        # The flange's measured twist, once for all of them.
        np.matmul(self.jq6, self.joint_velocities(), out=self._twist)
        for _, est in self._active:
            est.tick(index, self._twist, self.flange_rotation())
            self.chi_u[est.index] = est.kf.s
            self.chi_u_dot[est.index] = est.rate_m_s
        self._write_frame(self._active)

    def _write_frame(self, estimators: list[tuple[int, CoordinateEstimator]]) -> None:
        """The frame's estimate and std columns of ``estimators`` (each with its place in
        ``self.estimators``) after they changed: each trace row copies the frame."""
        frame = self.frame_est
        for k, est in estimators:
            frame[2 * k] = est.kf.s
            frame[2 * k + 1] = est.kf.std
