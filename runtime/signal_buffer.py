"""The signals a condition reads, as preallocated arrays the executor refreshes each tick.

Names, as the task language spells them: an output's name is its value (``z``);
``F<out>`` / ``M<out>`` the contact force or moment felt along a length or angle output
(``Fz``, ``Mpsi``); ``time_in_state`` and ``time`` [s]. ``travel(out)`` and ``error(out)``
read the entry values and references kept here too.

The compiled condition closures hold references to these arrays, so an array bound to a
new object after they are compiled would leave them reading a stale copy. The buffer is
therefore frozen: its arrays are fixed when it is made (the executor passes the tick's own
result and input buffers for ``y``, ``f_y`` and ``y_ref``) and only ever written in place.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True, eq=False)
class SignalBuffer:
    """Per-tick values, SI. Arrays are written in place; rebinding one raises.

    ``y`` [m or rad], ``f_y`` [N or N m], ``y_ref`` [m or rad]: one entry per output, in
    ``output_names`` order; given, they are used as they are (not copied), else allocated.
    ``y_entry``: the outputs when the current state was entered. ``clock``: ``[time_s,
    time_in_state_s]`` (scalars in an array, so closures can hold a reference to them).
    """

    output_names: tuple[str, ...]
    output_is_angle: tuple[bool, ...]
    y: np.ndarray = field(default_factory=lambda: np.zeros(0))
    f_y: np.ndarray = field(default_factory=lambda: np.zeros(0))
    y_ref: np.ndarray = field(default_factory=lambda: np.zeros(0))
    state_names: tuple[str, ...] = ()
    """The machine's states, in index order: ``entries(name)`` reads ``entries``."""
    stored_names: tuple[str, ...] = ()
    """The task's stored values (``store NAME = ...``), read from ``stored``."""
    y_entry: np.ndarray = field(init=False)
    y_rate: np.ndarray = field(init=False)
    entries: np.ndarray = field(init=False)
    stored: np.ndarray = field(init=False)
    clock: np.ndarray = field(init=False)
    index: dict[str, tuple[str, int]] = field(init=False)

    def __post_init__(self) -> None:
        n = len(self.output_names)
        for name in ("y", "f_y", "y_ref"):
            arr = getattr(self, name)
            if arr.size == 0 and n:
                object.__setattr__(self, name, np.zeros(n))
            elif arr.shape != (n,):
                raise ValueError(f"{name} has shape {arr.shape}, outputs are {n}")
        object.__setattr__(self, "y_entry", np.zeros(n))
        object.__setattr__(self, "y_rate", np.zeros(n))  # rate(out): runtime.motion
        # entries(state): how many times each state has been entered (the executor counts)
        object.__setattr__(self, "entries", np.zeros(len(self.state_names)))
        # Stored values: NaN until first kept (every comparison with NaN is false).
        object.__setattr__(self, "stored", np.full(len(self.stored_names), np.nan))
        object.__setattr__(self, "clock", np.zeros(2))
        index: dict[str, tuple[str, int]] = {}
        for i, (name, angle) in enumerate(zip(self.output_names, self.output_is_angle,
                                              strict=True)):
            index[name] = ("y", i)
            index[("M" if angle else "F") + name] = ("f_y", i)
        index["time"] = ("clock", 0)
        index["time_in_state"] = ("clock", 1)
        for i, name in enumerate(self.stored_names):
            index[name] = ("stored", i)
        object.__setattr__(self, "index", index)

    def array(self, kind: str) -> np.ndarray:
        arr: np.ndarray = getattr(self, kind)
        return arr

    def names(self) -> list[str]:
        return sorted(self.index)
