"""Task-model chains for solver tests, built in code (no parser needed)."""

from __future__ import annotations

import math

from dsl.model import AxisCoord, Chain, Fixed, RotateZYX, Translate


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
