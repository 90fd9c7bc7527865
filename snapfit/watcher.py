"""Something that watches a run: ``--video``'s recorder, ``--view``'s viewer.

The runtime drives the episode's robot itself; a watcher only hands the run a callback
(``RunOptions.after_step``) that is told the robot's time after every control period and
may render the simulator's state there. Nothing the runtime reads changes.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from dsl.model import Task
    from runtime.run_options import RunOptions
    from snapfit.episode import Episode


class Watcher(Protocol):
    """Something that watches a run: ``--video``'s recorder, ``--view``'s viewer."""

    def attach(self, task: Task, ep: Episode,
               options: RunOptions) -> Callable[[float], None]:
        """Before the run: set up, and return what to call after each control period (with
        the robot's time [s])."""
        ...

    def close(self) -> None:
        """After the run, whatever its end: finish and free what ``attach`` opened."""
        ...
