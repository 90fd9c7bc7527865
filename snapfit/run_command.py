"""``assembly-run run``: one simulated run, with the develop-one-step-at-a-time options.

``--until STATE`` stops when STATE is entered and saves a snapshot; ``--from SNAPSHOT``
resumes from one; ``--step`` pauses at each transition (Enter goes on, ``q`` stops there).
"""

from __future__ import annotations

import difflib
import json
import sys
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TextIO

import dsl
from dsl.errors import Diagnostic, TaskFileError
from runtime.executor import RunOptions, Status
from runtime.trace import StateVisit
from snapfit import snapshot as snap
from snapfit.errors import InternalError
from snapfit.outdir import check_out_parent
from snapfit.report import timeline_text
from snapfit.runner import compile_for_scene, run_episode, run_folder, write_outputs
from snapfit.tree_wiring import tree_router


def step_prompt(inp: TextIO, out: TextIO) -> Callable[[StateVisit, str], bool]:
    """The ``--step`` callback: show each transition, wait for Enter; ``q`` pauses there."""

    def ask(visit: StateVisit, nxt: str) -> bool:
        out.write(f"[t = {visit.t_end_s:7.3f} s] {visit.name} -> {nxt}  ({visit.exit})\n"
                  f"  Enter: go on, q: stop here > ")
        out.flush()
        answer = inp.readline()
        return answer.strip().lower() not in ("q", "quit")

    return ask


def run_command(file: str, seed: int, out: str, as_json: bool, until: str | None,
                from_snapshot: str | None, step: bool,
                params: Mapping[str, str] | None = None, misclassify: float = 0.0) -> int:
    """Run the command; returns the exit code (0 success or paused as asked, 1 failed).

    ``params``: parameter overrides (``--param NAME=VALUE``), name -> value text."""
    path = Path(file)
    check_out_parent(Path(out))  # a bad --out is found before the run, not after it
    task, warnings = dsl.load_file_with_warnings(path, params)
    for w in warnings:
        print(w.render(), file=sys.stderr)
    compiled = compile_for_scene(task)
    if task.tree is not None:
        tree_router(compiled.task, seed)  # a missing observation model: refused before the run
    names = [st.name for st in compiled.states]
    if until is not None and until not in names:
        close = difflib.get_close_matches(until, names, n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        raise TaskFileError([Diagnostic(
            f"--until: unknown state '{until}'{hint}; states are {', '.join(names)}")])
    options = RunOptions(stop_at=until,
                         on_transition=step_prompt(sys.stdin, sys.stdout) if step else None)
    robot_state = None
    if from_snapshot is not None:
        shot = snap.load(Path(from_snapshot), task)
        seed = shot.seed
        robot_state = shot.robot
        options.resume = shot.resume()
        if shot.source_sha256 != snap.file_sha256(path):
            print(f"note: {file} changed since the snapshot was taken; resuming in "
                  f"'{shot.state}' with the new file", file=sys.stderr)
    # The folder exists before the run, so that a run that fails has its traceback in it.
    folder = run_folder(Path(out), task, seed)
    try:
        report = run_episode(compiled, seed, options, robot_state=robot_state,
                             misclassify=misclassify)
    except TaskFileError:
        folder.rmdir()  # the snapshot did not fit: nothing ran, leave no empty folder
        raise
    except Exception as e:
        raise InternalError(f"the run of {file}, seed {seed}, failed: {e}", folder) from e
    write_outputs(report, folder, file)
    shot_path = None
    if report.robot_state is not None:
        shot_path = snap.save(snap.take(report.result, task, path, seed, report.robot_state),
                              folder / "snapshot.json")
    if as_json:
        summary = report.summary()
        summary["out_dir"] = str(folder)
        if shot_path is not None:
            summary["snapshot"] = str(shot_path)
        print(json.dumps(summary, indent=2))
    else:
        print(f"assembly-run: {file}, seed {seed}")
        print(timeline_text(report))
        print(f"wrote {folder}/ ({', '.join(p.name for p in report.files)})")
        if shot_path is not None:
            print(f"snapshot: {shot_path}  (go on with: assembly-run run {file} "
                  f"--from {shot_path})")
    paused_as_asked = report.result.status is Status.PAUSED
    return 0 if report.success or paused_as_asked else 1
