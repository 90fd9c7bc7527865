"""What the simulated arm measures of itself: joint positions and velocities, the flange's
pose and geometric Jacobian, refreshed once per control period.

:class:`KinematicReadings` recomputes MuJoCo's kinematics after the last physics step of a
period, so the readings match the measured joint positions. Nothing allocates: the joint
positions and the flange position are live views of ``qpos`` and ``site_xpos`` where they
can be (they hold them from one refresh to the next step: no copy); the rotation, the joint
rates and the Jacobian are arrays of their own. :meth:`KinematicReadings.write_into` makes
the flange position, rotation and Jacobian arrays of the caller's (the controller's input
buffers: the tick then copies nothing; the position is then copied from its live view at
each refresh). The estimator's numpy products on them give the same bits either way
(checked on the traces of docs/speed.md's cases: a memory change can change a BLAS sum's
rounding, so any such change is checked that way). Copies are slice assignments
(the same copy as ``np.copyto`` or ``take``, at a third of the cost), gathers the array
methods (``ndarray.take``: a third of the cost of ``np.take``).
"""

from __future__ import annotations

import mujoco
import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def _run_of(idx: NDArray[np.intp]) -> slice | None:
    """``idx`` as a slice when it is a run of consecutive indices (a view then gathers it for
    a third of ``take``'s cost), else None."""
    if idx.size and bool(np.all(np.diff(idx) == 1)):
        return slice(int(idx[0]), int(idx[-1]) + 1)
    return None


class KinematicReadings:
    """The readings of the joints at ``qadr`` (``qpos`` addresses) and ``vadr`` (dofs) and of
    the flange site ``flange`` (id) of ``model``/``data``.

    ``q`` [rad], ``qd`` [rad/s]: shape (n,); ``pos`` [m]: the flange origin in world, (3,);
    ``rot``: the flange rotation in world, (3, 3); ``jac``: the geometric flange Jacobian,
    world axes, (6, n), [linear; angular]. Each is the same array from one :meth:`refresh`
    to the next (its owner binds them once).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, qadr: NDArray[np.intp],
                 vadr: NDArray[np.intp], flange: int) -> None:
        n = len(qadr)
        self._m, self._d = model, data
        self._qadr, self._vadr = qadr, vadr
        self._flange = flange
        self.qd = np.zeros(n)
        self.rot = np.zeros((3, 3))
        self.jac = np.zeros((6, n))
        self._jac_all = np.zeros((6, model.nv))  # every dof: [linear; angular]
        self._jacp = self._jac_all[:3]
        self._jacr = self._jac_all[3:]
        # Views into MjData, made once (MjData's arrays never move).
        self._rot_view = data.site_xmat[flange].reshape(3, 3)
        self._qpos, self._qvel = data.qpos, data.qvel
        self._pos_view = data.site_xpos[flange]
        self.pos = self._pos_view
        self._pos_live = True  # False once written into a buffer of the caller's
        q_run, v_run = _run_of(qadr), _run_of(vadr)
        self._q_live = q_run is not None
        self.q = data.qpos[q_run] if q_run is not None else np.zeros(n)
        self._qd_view = data.qvel[v_run] if v_run is not None else None
        self._jac_view = self._jac_all[:, v_run] if v_run is not None else None

    def write_into(self, pos: FloatArray, rot: FloatArray, jac: FloatArray) -> None:
        """From now on refresh the flange position, rotation and Jacobian into ``pos`` (3,),
        ``rot`` (3, 3) and ``jac`` (6, n), their values now copied in: a controller's input
        buffers, which then need no copy of their own (the position is copied from its live
        view at each refresh)."""
        for name, given, now in (("pos", pos, self.pos), ("rot", rot, self.rot),
                                 ("jac", jac, self.jac)):
            if given.shape != now.shape:
                raise ValueError(f"{name} needs shape {now.shape}, not {given.shape}")
            given[:] = now
        self.pos, self.rot, self.jac = pos, rot, jac
        self._pos_live = False

    def refresh(self) -> None:
        """Recompute the kinematics from ``qpos`` and read them (after a period's last step,
        a reset, a restore)."""
        # Not mj_step1 (which would make the next step's mj_step2 do only the rest): it
        # also remakes the contacts without their forces, and the truth read after a run
        # (mj_contactForce) would see the new contacts with stale forces.
        m, d = self._m, self._d
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        if not self._q_live:
            self._qpos.take(self._qadr, out=self.q)
        if self._qd_view is not None:
            self.qd[:] = self._qd_view
        else:
            self._qvel.take(self._vadr, out=self.qd)
        if not self._pos_live:
            self.pos[:] = self._pos_view
        self.rot[:] = self._rot_view
        mujoco.mj_jacSite(m, d, self._jacp, self._jacr, self._flange)
        if self._jac_view is not None:
            self.jac[:] = self._jac_view
        else:
            self._jac_all.take(self._vadr, axis=1, out=self.jac)
