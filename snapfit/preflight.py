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
- the model files the task names (snap models, approach profiles, a tree's observation
  model), every problem of every file at once (``snapfit.model_files``);
- the runtime: every condition compiled for the executor (``runtime.executor.Executor``);
- a tree: its observation model and the classifier that reads it (``snapfit.tree_wiring``).

It returns the speeds the impact-speed cap would lower (``runtime.impact``), predicted at
the home pose of seed 0's episode: ``check`` and ``explain`` warn of them. A velocity with
a learned approach profile is predicted at its fast phase (``runtime.profiles``), the
speed the state's entry writes and the run caps.
"""

from __future__ import annotations

from dsl.builder.caller import source_line
from dsl.control_modes import VelocityMode
from dsl.errors import Diagnostic
from dsl.model import Task
from runtime.executor import Executor
from runtime.impact import SpeedCap
from runtime.profiles import ProfileRef
from runtime.run_options import RunOptions
from snapfit.episode import build_episode
from snapfit.model_files import check_model_files
from snapfit.runner import compile_for_scene
from snapfit.tree_wiring import tree_router


def preflight(task: Task) -> list[SpeedCap]:
    """Raise the TaskFileError (or SnapfitError) that ``run`` of ``task`` would raise
    before its first control tick; when ``run`` would start, return the speeds its
    impact-speed cap would lower, at home."""
    compiled = compile_for_scene(task, tick_backend="vm")
    episode = build_episode(task, seed=0)
    # Every model file at once (the executor's setup stops at the first kind that fails).
    check_model_files(compiled.task)
    # The executor's setup: buffers and every condition compiled (no tick, no motion).
    ex = Executor(compiled, episode.robot, RunOptions())
    ex.setup()
    tree_router(compiled.task, seed=0)
    ex.initialise()  # the robot read and the coordinates converged, still no tick
    caps = []
    for st in compiled.states:
        # A learned profile's fast phase is the speed the state's entry writes, and caps.
        ff, profiled = ex.profiles[st.index].fast_phase_ff(st.law.ff)
        caps += [cap for _, cap in ex.impact.caps_for(st, ff, st.law.kf, st.law.f_d,
                                                      profiled)]
    return caps


def cap_warnings(task: Task, caps: list[SpeedCap]) -> list[Diagnostic]:
    """Each cap as a warning at its state's constraint on the capped output."""
    out = []
    for cap in caps:
        c = task.states[cap.state].constraints.get(cap.output)
        pos = c.pos if c is not None else task.states[cap.state].pos
        key_path = f"states.{cap.state}.{cap.output}"
        if cap.profile is not None and isinstance(c, VelocityMode):  # at the model's path
            pos, key_path = c.profile_pos or pos, ProfileRef(cap.state, cap.output, c).key_path
        out.append(Diagnostic(f"{cap.text()}; at home, it is recomputed at the state's "
                              "entry", pos, key_path=key_path, severity="warning",
                              source_line=source_line(pos)))  # the caret, as every warning
    return out


__all__ = ["cap_warnings", "preflight"]
