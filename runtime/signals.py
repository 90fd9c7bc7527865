"""The signals a condition reads, as preallocated arrays the executor refreshes each tick.

Names, as the task language spells them: an output's name is its value (``z``);
``F<out>`` / ``M<out>`` the contact force or moment felt along a length or angle output
(``Fz``, ``Mpsi``); ``time_in_state`` and ``time`` [s]. ``travel(out)`` and ``error(out)``
read the entry values and references kept here too.
"""

from __future__ import annotations

import numpy as np


class Signals:
    """Per-tick values, SI. Arrays are written in place; never rebound."""

    def __init__(self, output_names: tuple[str, ...], output_is_angle: tuple[bool, ...]) -> None:
        n = len(output_names)
        self.output_names = output_names
        self.y = np.zeros(n)
        self.f_y = np.zeros(n)
        self.y_entry = np.zeros(n)
        self.y_ref = np.zeros(n)
        # Scalars live in a small array so closures can hold a reference to it.
        self.clock = np.zeros(2)  # [time_s, time_in_state_s]
        self.index: dict[str, tuple[str, int]] = {}
        for i, (name, angle) in enumerate(zip(output_names, output_is_angle, strict=True)):
            self.index[name] = ("y", i)
            self.index[("M" if angle else "F") + name] = ("f_y", i)
        self.index["time"] = ("clock", 0)
        self.index["time_in_state"] = ("clock", 1)

    def array(self, kind: str) -> np.ndarray:
        arr: np.ndarray = getattr(self, kind)
        return arr

    def names(self) -> list[str]:
        return sorted(self.index)
