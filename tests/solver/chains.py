"""Task-model chains for solver tests, built in code (no parser needed)."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
from scipy.spatial.transform import Rotation

from dsl.chains import AxisCoord, Chain, Fixed, RotateZYX, Translate


def estop_chain(tool_length_m: float = 0.15) -> Chain:
    """The e-stop chain: slot -> xyz -> flip + ZYX -> tool length and the grasp error z_u."""
    return Chain(
        o1="slot", f1="above_slot", f2="switch_tip", o2="flange",
        o1_f1=(Translate(axes=(AxisCoord(axis="x", coord="x"), AxisCoord(axis="y", coord="y"),
                               AxisCoord(axis="z", coord="z"))),),
        f1_f2=(Fixed(rpy_rad=(math.pi, 0.0, 0.0)), RotateZYX(coords=("phi", "theta", "psi"))),
        f2_o2=(Fixed(xyz_m=(0.0, 0.0, -tool_length_m)),
               Translate(axes=(AxisCoord(axis="z", coord="z_u", sign=-1),), uncertain=True)),
    )


def twisted_chain() -> Chain:
    """A less regular chain: rotation first, translations along mixed axes, offsets."""
    return Chain(
        o1="a", f1="b", f2="c", o2="flange",
        o1_f1=(Fixed(xyz_m=(0.1, -0.2, 0.05), rpy_rad=(0.2, -0.1, 0.3)),
               RotateZYX(coords=("a1", "a2", "a3"))),
        f1_f2=(Translate(axes=(AxisCoord(axis="y", coord="ty"),
                               AxisCoord(axis="x", coord="tx", sign=-1))),
               Fixed(rpy_rad=(0.0, 0.4, 0.0))),
        f2_o2=(Translate(axes=(AxisCoord(axis="z", coord="tz"),)),
               RotateZYX(coords=("u1", "u2", "u3"), uncertain=True)),
    )


def fd_twist_jacobian(pose: ca.Function, chi_f: np.ndarray, chi_u: np.ndarray, wrt: str,
                      h: float = 1e-6) -> np.ndarray:
    """Central differences of a chain's pose (o2 in o1) in each coordinate: [linear; angular].

    The angular part is found without the solver's own ``vee(dR R^T)``: the rotation between
    the two poses at ``-h`` and ``+h`` as a rotation vector (scipy), over ``2 h``. ``wrt``:
    ``"f"`` (feature coordinates) or ``"u"`` (uncertainty coordinates).
    """
    x = chi_f if wrt == "f" else chi_u
    cols = []
    for i in range(x.size):
        d = np.zeros(x.size)
        d[i] = h
        args_p = (chi_f + d, chi_u) if wrt == "f" else (chi_f, chi_u + d)
        args_m = (chi_f - d, chi_u) if wrt == "f" else (chi_f, chi_u - d)
        rp, pp = (np.array(v) for v in pose(*args_p))
        rm, pm = (np.array(v) for v in pose(*args_m))
        lin = (pp - pm).ravel() / (2 * h)
        ang = Rotation.from_matrix(rp @ rm.T).as_rotvec() / (2 * h)
        cols.append(np.concatenate([lin, ang]))
    return np.array(cols).T
