"""The choices of one run (:class:`RunOptions`) and where a resumed run starts (:class:`Resume`).

None of them changes the physics: they say when a run pauses or ends, what it records, and
whom it calls on the way (``run --step``, ``--until``, ``--video``, a tree's router).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from runtime.trace import StateVisit
from runtime.tree import TreeRouter

# A run that reaches no final state in this long is cut short (its states' own timeouts
# normally end it much earlier). Simulated time [s].
MAX_EPISODE_S = 120.0


@dataclass(frozen=True)
class Resume:
    """Where a resumed run starts: the state to enter and what came before it.

    Built from a snapshot that a ``stop_at`` run saved; the robot must already be restored
    to that snapshot's physical state.
    """

    state: str
    visits: tuple[StateVisit, ...] = ()
    peak_force_n: float = 0.0
    peak_torque_nm: float = 0.0
    estimates: dict[str, tuple[float, float]] = field(default_factory=dict)
    """Each estimator's estimate and std [m] when the run paused (``RunResult.estimates``)."""
    peak_raw_force_n: float = 0.0
    peak_raw_torque_nm: float = 0.0


@dataclass
class RunOptions:
    """Choices of one run. Every field is explicit; none changes the physics."""

    stop_at: str | None = None
    """Name of a state: the run ends (``PAUSED``) when it is entered."""
    timed: bool = False
    """Record the controller's cost per tick [s] (``assembly-run bench``)."""
    on_transition: Callable[[StateVisit, str], bool | None] | None = None
    """Called at each transition with the visit just ended and the next state's name;
    returning ``False`` pauses the run there (``--step``'s quit)."""
    max_episode_s: float = MAX_EPISODE_S
    resume: Resume | None = None
    """Start in this state instead of the task's initial one (``run --from SNAPSHOT``)."""
    router: TreeRouter | None = None
    """Chooses the branches of a task sequence tree (``runtime.tree``); reset per run."""
    before_stop: Callable[[], None] | None = None
    """Called as the run ends, before the robot is stopped: ``run --until`` saves the robot's
    state here, so ``--from`` goes on with the motion the pause cut, not a stopped arm."""
    after_step: Callable[[float], None] | None = None
    """Called after each control period of the robot with its time [s]: ``run --video``
    renders a frame there, ``run --view`` paces its window. It reads; it changes nothing."""
