"""A run's estimators at work: their estimates are the tick's ``chi_u`` and ``chi_u_dot``.

Each estimator (runtime.estimator) updates in the states that name it, from the flange's
measured twist; elsewhere its estimate stands, and so do the ``chi_u`` and ``chi_u_dot``
its last update wrote (no work per tick for it). After each update the trace frame's
estimate and std columns are written (runtime.tick_buffers).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from runtime.estimator import CoordinateEstimator


class Estimation:
    """``estimators`` writing ``chi_u``, ``chi_u_dot`` and the frame's ``frame_est`` [m,
    m/s]; the twist is ``jq6`` (the flange Jacobian's buffer) times ``joint_velocities()``,
    the rotation ``flange_rotation()`` (the robot's). ``resumed``: each estimator's estimate
    and std [m] when a resumed run paused (``Resume.estimates``)."""

    def __init__(self, estimators: list[CoordinateEstimator], chi_u: np.ndarray,
                 chi_u_dot: np.ndarray, frame_est: np.ndarray, jq6: np.ndarray,
                 joint_velocities: Callable[[], np.ndarray],
                 flange_rotation: Callable[[], np.ndarray],
                 resumed: Mapping[str, tuple[float, float]]) -> None:
        self.estimators = estimators
        self._chi_u = chi_u
        self._chi_u_dot = chi_u_dot
        self._frame_est = frame_est
        self._jq6 = jq6
        self._joint_velocities = joint_velocities  # bound once: no attribute chain per tick
        self._flange_rotation = flange_rotation
        self._twist = np.zeros(6)
        self._state = -1
        self._active: list[tuple[int, CoordinateEstimator]] = []
        for est in estimators:
            if est.name in resumed:  # a resumed run goes on from the paused run's estimate
                est.kf.s, std = resumed[est.name]
                est.kf.p = std * std
            chi_u[est.index] = est.kf.s
        self._write_frame(list(enumerate(estimators)))

    def enter(self, state: int) -> bool:
        """On entering state ``state`` (its index): whether any estimator updates there."""
        self._state = state
        self._active = [(k, e) for k, e in enumerate(self.estimators) if state in e.states]
        return bool(self._active)

    def tick(self) -> None:
        """One update of the estimators of this state: the flange's twist in, chi_u out."""
        index = self._state
        # The flange's measured twist, once for all of them.
        np.matmul(self._jq6, self._joint_velocities(), out=self._twist)
        for _, est in self._active:
            est.tick(index, self._twist, self._flange_rotation())
            self._chi_u[est.index] = est.kf.s
            self._chi_u_dot[est.index] = est.rate_m_s
        self._write_frame(self._active)

    def _write_frame(self, estimators: list[tuple[int, CoordinateEstimator]]) -> None:
        """The frame's estimate and std columns of ``estimators`` (each with its place in
        ``self.estimators``) after they changed: each trace row copies the frame."""
        frame = self._frame_est
        for k, est in estimators:
            frame[2 * k] = est.kf.s
            frame[2 * k + 1] = est.kf.std
