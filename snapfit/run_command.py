"""``assembly-run run``: one simulated run, with the develop-one-step-at-a-time options.

``--until STATE`` stops when STATE is entered and saves a snapshot; ``--from SNAPSHOT``
resumes from one; ``--step`` pauses at each transition (Enter goes on, ``q`` stops there).
"""

from __future__ import annotations

import json
import math
import shlex
import shutil
import sys
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TextIO

import dsl
from dsl.errors import Diagnostic, TaskFileError
from dsl.model import Task
from dsl.name_suggestions import did_you_mean
from dsl.pending import is_pending
from dsl.signal_typing import expr_dims
from dsl.units import ANGLE, LENGTH, format_quantity
from runtime.run_options import RunOptions
from runtime.run_result import Status
from runtime.trace import StateVisit, UnreadableTraceError, read_rows
from snapfit import snapshot as snap
from snapfit.episode import build_episode
from snapfit.errors import InternalError, UsageError, report_interrupted
from snapfit.model_files import check_model_files
from snapfit.model_notes import provenance_notes
from snapfit.outdir import RUN_OUT, check_out_parent
from snapfit.report import timeline_text
from snapfit.runner import compile_for_scene, run_episode, run_folder, write_outputs
from snapfit.tree_wiring import tree_options_note, tree_router
from snapfit.video import VideoRecorder
from snapfit.watcher import Watcher
from solver.compile import CompiledState, CompiledTask


def go_on_command(file: str, snapshot: Path, params: Mapping[str, str] | None,
                  out: str) -> str:
    """The command that resumes a run from its ``snapshot`` as it was run: the same task
    file, ``--param`` overrides and ``--out`` (shell-quoted)."""
    words = ["assembly-run", "run", file, "--from", str(snapshot)]
    for name, value in (params or {}).items():
        words += ["--param", f"{name}={value}"]
    if out != RUN_OUT:
        words += ["--out", out]
    return shlex.join(words)


def _exits(st: CompiledState) -> list[int]:
    """The states (indices) an exit of ``st`` leads to: its transitions, its timeout and its
    ``on_failure``, in that order."""
    return [*(i for _, i in st.transitions),
            *(i for i in (st.timeout_target, st.on_failure) if i is not None)]


def _first_after(compiled: CompiledTask, name: str) -> str:
    """The working states an exit of state ``name`` leads to, as a message lists them
    (``y_search``; ``a or b``), or ``none`` when every exit is a final state."""
    states = compiled.states
    st = next(s for s in states if s.name == name)
    names = list(dict.fromkeys(states[i].name for i in _exits(st) if states[i].final is None))
    return " or ".join(f"'{n}'" for n in names) if names else "none"


def _entered_after(compiled: CompiledTask, start: str) -> set[str]:
    """The states a run in state ``start`` may enter after it (by its exits, one after
    another; ``start`` itself only if an exit leads back)."""
    states = compiled.states
    seen: set[str] = set()
    todo = [s for s in states if s.name == start]
    while todo:
        for i in _exits(todo.pop()):
            if states[i].name not in seen:
                seen.add(states[i].name)
                todo.append(states[i])
    return seen


def _params_words(params: Mapping[str, str]) -> str:
    """``--param a=1 mm --param b=2 N``, or ``no --param``."""
    if not params:
        return "no --param"
    return " ".join(f"--param {shlex.quote(f'{n}={v}')}" for n, v in params.items())


def _drop_unfinished(folder: Path, what: str) -> int:
    """Ctrl-C before a run's outputs were all written: remove its folder (this command made
    it, new, and a part of the files would pass for a finished run) and say so, in the one
    line an interruption prints (``what`` was cut short, and what was removed); return the
    exit code of an interruption."""
    shutil.rmtree(folder, ignore_errors=True)
    return report_interrupted(f"{what}; nothing was kept ({folder} removed)")


def tripping_values(visit: StateVisit, task: Task | None) -> str:
    """``Fy = 3.02 N, travel(y) = -9.1 mm``: the compared quantities when the exit fired."""
    shown = []
    for expr, value in visit.readings:
        dims = expr_dims(expr, task) if task is not None else None
        # 4 digits in the unit the file most likely uses: enough to see how far past its
        # bound a value went.
        if dims == ANGLE:
            text = f"{math.degrees(value):.4g} deg"
        elif dims == LENGTH:
            text = f"{value * 1000:.4g} mm"
        elif isinstance(dims, tuple):
            number, _, unit = format_quantity(value, dims).partition(" ")
            text = f"{float(number):.4g} {unit}".rstrip()
        else:
            text = f"{value:.4g}"
        shown.append(f"{expr.to_text()} = {text}")
    return ", ".join(shown)


def _is_terminal(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):  # closed, or no file behind it
        return False


def step_prompt(inp: TextIO, out: TextIO, task: Task | None = None
                ) -> Callable[[StateVisit, str], bool]:
    """The ``--step`` callback: show each transition and the values that tripped it, wait
    for Enter; ``q`` pauses there. ``task``: for the values' units (SI without it)."""

    def ask(visit: StateVisit, nxt: str) -> bool:
        values = tripping_values(visit, task)
        out.write(f"[t = {visit.t_end_s:7.3f} s] {visit.name} -> {nxt}  ({visit.exit})\n"
                  + (f"  values: {values}\n" if values else "")
                  + "  Enter: go on, q: stop here > ")
        out.flush()
        answer = inp.readline()
        if not _is_terminal(inp):  # no terminal echoed it: the answer, or its input's end
            out.write(f"{answer.rstrip(chr(10))}\n" if answer else "(end of input)\n")
        return answer.strip().lower() not in ("q", "quit")

    return ask


def run_command(file: str, seed: int | None, out: str, as_json: bool, until: str | None,
                from_snapshot: str | None, step: bool,
                params: Mapping[str, str] | None = None, watch: Watcher | None = None,
                misclassify: float = 0.0, replan: bool = True) -> int:
    """Run the command; returns the exit code (0 success or paused as asked, 1 failed, 130
    interrupted: the run's folder removed).

    ``params``: parameter overrides (``--param NAME=VALUE``), name -> value text.
    ``seed``: None for the default (0, or the snapshot's with ``from_snapshot``)."""
    path = Path(file)
    check_out_parent(Path(out))  # a bad --out is found before the run, not after it
    task, warnings = dsl.load_file_with_warnings(path, params, pending=until)
    for w in warnings:
        print(w.render(), file=sys.stderr)
    notes = provenance_notes(task)  # models learned on another task: after what is refused
    if until is not None and is_pending(task, until):
        print(f"note: '{until}' is not written yet; the run pauses when the machine would "
              f"enter it", file=sys.stderr)
    if (note := tree_options_note(task, misclassify, replan)) is not None:
        print(note, file=sys.stderr)
    compiled = compile_for_scene(task)
    if task.tree is not None:
        tree_router(compiled.task, seed or 0)  # a missing observation model: refused first
    names = [st.name for st in compiled.states]
    if until is not None and until not in names:
        raise TaskFileError([Diagnostic(f"--until: unknown state '{until}'"
                                        f"{did_you_mean(until, names)}; states are "
                                        f"{', '.join(names)}")])
    if until is not None and from_snapshot is None and until == task.initial:
        # A pause is taken on entering a state by a transition; the run starts in this one.
        raise TaskFileError([Diagnostic(
            f"--until {until}: '{until}' is the initial state, where the run starts, so "
            f"there is nothing to pause before; name a later state (the first after it: "
            f"{_first_after(compiled, until)})")])
    finals = [st.name for st in compiled.states if st.final is not None]
    if until in finals:
        # A pause is taken on entering a state; a final one ends the run instead.
        raise TaskFileError([Diagnostic(
            f"--until {until}: '{until}' is a final state, where the run ends by itself with "
            f"no snapshot; name a working state to pause in")])
    if step and not sys.stdin.isatty():
        print("note: --step reads its answers from standard input, which is not a terminal "
              "here: each pause takes the next line (q stops), and at its end the run goes "
              "on without pausing", file=sys.stderr)
    prompts = sys.stderr if as_json else sys.stdout  # with --json, stdout is the JSON alone
    options = RunOptions(stop_at=until,
                         on_transition=step_prompt(sys.stdin, prompts, task) if step else None)
    robot_state = None
    if from_snapshot is not None:
        shot = snap.load(Path(from_snapshot), task)
        if seed is not None and seed != shot.seed:
            # The snapshot's truth was sampled from its seed: another one cannot be resumed.
            raise TaskFileError([Diagnostic(
                f"--seed {seed}: the snapshot {from_snapshot} was taken with seed {shot.seed}, "
                f"and a resumed run keeps the snapshot's seed (its sampled truth); leave out "
                f"--seed, or take a snapshot of seed {seed} with --until")])
        if until is not None and until == shot.state:
            raise TaskFileError([Diagnostic(
                f"--until {until}: the snapshot resumes in '{until}' itself, and a pause is "
                f"taken on entering a state; name a state after it")])
        if shot.params is not None and dict(params or {}) != shot.params:
            print(f"note: the snapshot's run had {_params_words(shot.params)}, this one "
                  f"has {_params_words(dict(params or {}))}; resuming in '{shot.state}' "
                  "with this run's values", file=sys.stderr)
        if (until is not None and task.tree is None
                and until not in _entered_after(compiled, shot.state)):
            print(f"note: --until {until}: no exit leads from '{shot.state}', where the "
                  f"snapshot resumes, to '{until}', so the run will not pause there; it "
                  "runs to its end", file=sys.stderr)
        seed = shot.seed
        robot_state = shot.robot
        options.resume = shot.resume()
        if shot.source_sha256 != snap.file_sha256(path):
            if shot.source_file and Path(shot.source_file) != path.absolute():
                print(f"note: the snapshot was taken with {shot.source_file}, not {file}; "
                      f"resuming in '{shot.state}' with {file}", file=sys.stderr)
            else:
                print(f"note: {file} changed since the snapshot was taken; resuming in "
                      f"'{shot.state}' with the new file", file=sys.stderr)
    seed = 0 if seed is None else seed
    # The folder exists before the run, so that a run that fails has its traceback in it.
    folder = run_folder(Path(out), task, seed)
    try:
        # The scene, the robot and the model files first: their mistakes are refused (exit
        # 2) before the notes are printed, as check refuses them before its notes.
        episode = build_episode(compiled.task, seed)
        check_model_files(compiled.task)
        for n in notes:
            print(n.render(), file=sys.stderr)
        report = run_episode(compiled, seed, options, episode=episode,
                             robot_state=robot_state, watch=watch, misclassify=misclassify,
                             replan=replan)
    except (TaskFileError, UsageError):
        # The snapshot did not fit, or the video cannot be made (no camera of that name, no
        # offscreen OpenGL): nothing ran, leave no empty folder.
        folder.rmdir()
        raise
    except KeyboardInterrupt:
        return _drop_unfinished(folder, f"the run of {file}, seed {seed}, did not finish")
    except BrokenPipeError:
        # The reader of --step's prompts went away (| head): the run is cut off, not failed;
        # its folder goes as an interrupted run's, and nothing more is printed (exit 141).
        shutil.rmtree(folder, ignore_errors=True)
        raise
    except Exception as e:
        raise InternalError(f"the run of {file}, seed {seed}, failed: {e}", folder) from e
    if from_snapshot is not None:  # the run before the snapshot, so the outputs show it whole
        try:
            before = read_rows(Path(from_snapshot).parent, report.result.trace.columns,
                               report.result.trace.state_names)
        except UnreadableTraceError as e:
            before = None
            print(f"note: {e.path}: {e.problem}, so the run before the snapshot is not "
                  f"shown: the new trace.csv and states.png start where it resumed, in "
                  f"'{shot.state}'", file=sys.stderr)
        if before is not None:
            report.result.trace.prepend_rows(before)
    try:
        write_outputs(report, folder, file)
        shot_path = None
        if report.robot_state is not None:
            shot_path = snap.save(snap.take(report.result, task, path, seed,
                                            report.robot_state, params),
                                  folder / "snapshot.json")
    except KeyboardInterrupt:
        return _drop_unfinished(folder, f"the outputs of the run of {file}, seed {seed}, "
                                        "were not all written")
    except Exception as e:  # the traceback into the run folder, as for the run itself
        raise InternalError(f"the outputs of the run of {file}, seed {seed}, could not be "
                            f"written: {e}", folder) from e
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
            print(f"snapshot: {shot_path}  (go on with: "
                  f"{go_on_command(file, shot_path, params, out)})")
        if isinstance(watch, VideoRecorder):
            print(f"video: {watch.path} ({watch.frames} frames at {watch.fps:g} per simulated "
                  f"second, camera {watch.camera}, rendered with {watch.backend})")
    paused_as_asked = report.result.status is Status.PAUSED
    return 0 if report.success or paused_as_asked else 1
