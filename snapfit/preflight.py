"""``check`` makes every refusal ``run`` makes about a task file, without running physics.

``dsl.load`` checks what the file alone says. What needs the solver or the simulator to
know is checked here by running the very code ``run`` runs up to the first physics step,
so the messages and positions are ``run``'s own:

- the built-in scene: its name, parameters and uncertainties (``snapfit.episode``);
- the compile: chains against the scene's frames, outputs independent of each other
  (the tick is built for CasADi's VM: no C compiler, about 0.1 s for the e-stop task);
- the simulated robot: joint, flange and sensor names in the model, the control period
  and the sensor filter window against the physics timestep (``sim.MujocoRobot``),
  the home pose (the episode of seed 0 is built and reset; no control tick is taken);
- the runtime: every condition compiled for the executor (``runtime.executor.Executor``);
- a tree: its observation model and the classifier that reads it (``snapfit.tree_wiring``).
"""

from __future__ import annotations

from dsl.model import Task
from runtime.executor import Executor, RunOptions
from snapfit.episode import build_episode
from snapfit.runner import compile_for_scene
from snapfit.tree_wiring import tree_router


def preflight(task: Task) -> None:
    """Raise the TaskFileError (or SnapfitError) that ``run`` of ``task`` would raise
    before its first control tick; return None when ``run`` would start."""
    compiled = compile_for_scene(task, tick_backend="vm")
    episode = build_episode(task, seed=0)
    # The executor's setup: buffers and every condition compiled (no tick, no motion).
    Executor(compiled, episode.robot, RunOptions()).setup()
    tree_router(compiled.task, seed=0)


__all__ = ["preflight"]
