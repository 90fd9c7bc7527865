"""Run a task in simulation: compile, build the episode, execute, summarise, write outputs.

The summary is the runtime's verdict (``success``, states, peaks) plus ``sim_truth``, the
simulator's ground truth, added here and only here, after the run.
"""

from __future__ import annotations

import dataclasses
import json
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from dsl.errors import Diagnostic, TaskFileError
from dsl.model import Task
from dsl.tree_lowering import lower_tree
from runtime.executor import run
from runtime.run_options import RunOptions
from runtime.run_result import RunResult, Status
from sim import SimError
from snapfit.episode import Episode, build_episode, resolved, scene_frames
from snapfit.outdir import new_run_dir
from snapfit.tree_wiring import tree_router
from snapfit.watcher import Watcher
from solver.compile import CompiledTask, compile_task
from solver.errors import SolverError


def compile_for_scene(task: Task, tick_backend: Literal["native", "vm"] = "native"
                      ) -> CompiledTask:
    """Compile ``task`` against the nominal frames of its built-in scene.

    A task the solver refuses (outputs that depend on each other, a scene frame the scene
    lacks) is a TaskFileError at the outputs or the chain, like any mistake in the file.
    """
    task = resolved(task)
    try:
        # A tree runs as states (dsl.tree_lowering); its router chooses the branches.
        return compile_task(lower_tree(task), scene_frames(task), tick_backend)
    except SolverError as e:
        raise TaskFileError([_located(task, e)]) from e


def _located(task: Task, e: SolverError) -> Diagnostic:
    """A solver refusal as a diagnostic at the part of the task it is about."""
    if e.problem == "outputs" and task.outputs:
        first = next(iter(task.outputs))
        return Diagnostic(e.detail, task.outputs[first].pos, "outputs")
    if e.problem == "chain":
        for name, chain in task.chains.items():
            if f"'{name}'" in e.detail or task.frames[chain.o1].ref in e.detail:
                return Diagnostic(e.detail, chain.pos, f"chains.{name}")
    return Diagnostic(str(e), task.pos)


@dataclass
class RunReport:
    """A finished simulated run: the runtime's result and the simulator's truth, apart."""

    task: Task
    seed: int
    result: RunResult
    sim_truth: dict[str, Any]
    sampled: dict[str, float]
    wall_s: float
    out_dir: Path | None = None
    files: list[Path] = field(default_factory=list)
    robot_state: dict[str, Any] | None = None
    """The robot's simulator state when the run paused (for a snapshot), else None."""

    @property
    def success(self) -> bool:
        return self.result.success

    def summary(self) -> dict[str, Any]:
        out = {"task": self.task.task, "seed": self.seed, **self.result.summary()}
        if self.task.params:  # the values this run used, --param overrides included
            out["params"] = {name: p.text for name, p in self.task.params.items()}
        out["sim_truth"] = self.sim_truth
        # The runtime's estimates of the uncertainty coordinates, beside the truth they estimate.
        out["estimates"] = {name: {"value_m": round(v, 7), "std_m": round(sd, 7)}
                            for name, (v, sd) in self.result.estimates.items()}
        out["sampled_uncertainties"] = {k: round(v, 6) for k, v in sorted(self.sampled.items())}
        out["realtime_factor"] = round(self.result.cycle_time_s / max(self.wall_s, 1e-9), 2)
        return out


def run_episode(compiled: CompiledTask, seed: int, options: RunOptions | None = None,
                episode: Episode | None = None,
                robot_state: dict[str, Any] | None = None,
                watch: Watcher | None = None, misclassify: float = 0.0,
                replan: bool = True) -> RunReport:
    """Run one seeded episode of a compiled task.

    robot_state: a snapshot's robot state to restore before running (``run --from``); the
    episode is rebuilt from ``seed`` first, so the scene's sampled truth is the same.
    watch: a video recorder or a viewer (``run --video``, ``run --view``), closed after.
    A task with a tree gets a fresh router (``snapfit.tree_wiring``) unless ``options``
    has one; ``misclassify``: its label-swap probability (``--misclassify``); ``replan``:
    whether it re-plans online (``--no-replan``).
    """
    options = options or RunOptions()
    if compiled.task.tree is not None and options.router is None:
        options = dataclasses.replace(options, router=tree_router(
            compiled.task, seed, misclassify, replan=replan))
    ep = episode or build_episode(compiled.task, seed)
    if robot_state is not None:
        try:
            ep.robot.restore_state(robot_state)
        except (KeyError, TypeError, ValueError, SimError) as e:
            raise TaskFileError([Diagnostic(
                f"the snapshot's robot state does not fit this scene ({type(e).__name__}: "
                f"{e}); take a new snapshot with --until")]) from e
    saved: list[dict[str, Any]] = []
    if options.stop_at is not None or options.on_transition is not None:
        # A pause (--until, or q at a --step prompt) saves the state before the stop.
        options = dataclasses.replace(
            options, before_stop=lambda: saved.append(ep.robot.save_state()))
    t0 = time.perf_counter()
    if watch is None:
        result = run(compiled, ep.robot, options)
    else:
        try:
            options = dataclasses.replace(
                options, after_step=watch.attach(compiled.task, ep, options))
            result = run(compiled, ep.robot, options)
        finally:
            watch.close()
    wall = time.perf_counter() - t0
    report = RunReport(task=compiled.task, seed=seed, result=result,
                       sim_truth=ep.truth_summary(), sampled=ep.sampled, wall_s=wall)
    report.robot_state = saved[-1] if result.status is Status.PAUSED and saved else None
    return report


def run_folder(out_parent: Path, task: Task, seed: int) -> Path:
    """A NEW folder for one run of ``task`` under ``out_parent``: ``<task>-seed<seed>-<time>``."""
    return new_run_dir(out_parent, f"{task.task}-seed{seed}")


def write_outputs(report: RunReport, folder: Path, source: str) -> Path:
    """Write trace, summary and plot into ``folder`` (a :func:`run_folder`); return it."""
    from snapfit.plot import plot_run  # matplotlib only when files are written

    report.result.trace.meta.update({"task": report.task.task, "source": source,
                                     "seed": report.seed})
    csv_path, meta_path = report.result.trace.save(folder)
    summary_path = folder / "summary.json"
    summary_path.write_text(json.dumps(report.summary(), indent=2) + "\n", encoding="utf-8")
    verdict = "success" if report.success else report.result.status.value
    png = plot_run(report.result.trace, folder / "states.png",
                   f"{report.task.task}, seed {report.seed}: {verdict}", report.task)
    report.out_dir = folder
    report.files = [csv_path, meta_path, summary_path, png]
    return folder
