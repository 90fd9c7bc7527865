"""``assembly-run``: check, run and benchmark task files.

Exit codes: 0 success; 1 the task ran but failed or was aborted; 2 bad input you can fix
in the task file or on the command line (a positioned message, never a traceback); 3 the
simulator or the program failed (a one-line message naming the file that holds the
traceback). :mod:`snapfit.errors` sorts the errors. Every command has ``--help``.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path

import dsl
from dsl.errors import TaskFileError
from dsl.load import SYNTAX_SUFFIXES
from dsl.params import parse_overrides
from dsl.relocate import relocated
from dsl.yaml.writer import NotWritableError
from snapfit.errors import (
    EXIT_BAD_INPUT,
    EXIT_INTERNAL,
    EXIT_OK,
    EXIT_PIPE_CLOSED,
    PROG,
    InternalError,
    UsageError,
    one_line,
    report_interrupted,
    write_traceback,
)
from snapfit.learn_command import add_learn_parser
from snapfit.outdir import RUN_OUT, OutputExistsError, OutputPathError, refuse_existing
from snapfit.report import check_text
from snapfit.subcommand import (
    TASK_FILE_HELP,
    add_command,
    json_option,
    misclassify_option,
    output_option,
    param_option,
    parse_count,
    parse_seed,
    parse_workers,
    refuse_unknown,
    whole_number,
)
from snapfit.tree_graph import MAX_DEPTH as TREE_DEPTH
from snapfit.watcher import Watcher
from solver.errors import SolverError

DEFAULT_OUT = Path(RUN_OUT)


def _load(path: str) -> tuple[dsl.Task, list[dsl.Diagnostic]]:
    """The task and its warnings, each warning with its file position and source line."""
    return dsl.load_file_with_warnings(Path(path))


def _print_diagnostics(diags: Sequence[dsl.Diagnostic]) -> None:
    """Each diagnostic as it renders: ``file:line:col: error: ...`` at a place in a file,
    and one at none (an option's value, a snapshot) after the program's name, as every
    other error line of the command says it (``assembly-run: error: ...``)."""
    for d in diags:
        text = d.render()
        print(text if d.pos is not None else f"{PROG}: {text}", file=sys.stderr)


def cmd_check(args: argparse.Namespace) -> int:
    """Validate a task file: syntax, names, units, 6-DOF accounting, modes, reachability.
    Exit 0 if valid, 2 if not."""
    task, warnings = _load(args.file)
    from snapfit.model_notes import provenance_notes
    from snapfit.preflight import cap_warnings, preflight

    # What run would refuse, refused here (no physics is run); the speeds it would cap.
    warnings = [*warnings, *cap_warnings(task, preflight(task))]
    # Models learned on another task: notes, which --strict does not count (no fault), for
    # a task run would take (as run prints them: a mistake first, and alone).
    notes = provenance_notes(task)
    _print_diagnostics([*warnings, *notes])
    if args.strict and warnings:
        print(f"{args.file}: error: {len(warnings)} warning(s), treated as errors (--strict)",
              file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.json:
        print(dsl.to_json(task))
    else:
        print(check_text(task, args.file, len(warnings), len(notes)))
    return EXIT_OK


def cmd_run(args: argparse.Namespace) -> int:
    """Run a task in the MuJoCo simulation; print the state timeline and the result; write
    trace, summary.json and a plot into a new folder under --out. Exit 0 success (or paused
    as --until asked), 1 failed or aborted, 2 bad input, 3 a simulator or internal error,
    130 interrupted (the unfinished run's folder removed)."""
    from snapfit.run_command import run_command

    return run_command(args.file, args.seed, args.out, args.json, args.until,
                       args.from_snapshot, args.step, params=parse_overrides(args.param),
                       watch=watch_of(args), misclassify=args.misclassify,
                       replan=args.replan)


def _watch_options(r: argparse.ArgumentParser) -> None:
    """``run --video/--camera/--fps`` and ``run --view`` (docs/watching.md)."""
    r.add_argument("--video", metavar="FILE.mp4",
                   help="record the run offscreen into a NEW MP4 file (needs the extra "
                   "snapfit[video]): the state and the contact force drawn on each frame")
    # None when not given: without --video they are refused, not silently unused
    r.add_argument("--camera", default=None,
                   help="with --video, the video's camera: overview, slot (default), side, "
                   "or a camera of the model")
    r.add_argument("--fps", type=float, default=None,
                   help="with --video, frames per second of simulated time (30 to 240, "
                   "default 30)")
    r.add_argument("--view", action="store_true",
                   help="watch the run in MuJoCo's interactive viewer (needs a display)")


def watch_of(args: argparse.Namespace) -> Watcher | None:
    """The watcher ``run``'s options ask for (a recorder, a viewer), or None. A video
    option without ``--video`` is refused: the run would go on and record nothing."""
    given = [flag for flag, value in (("--camera", args.camera), ("--fps", args.fps))
             if value is not None]
    if args.video is None and given:
        they = " and ".join(given)
        raise UsageError(f"{they} {'needs' if len(given) == 1 else 'need'} --video FILE.mp4: "
                         f"{'it sets' if len(given) == 1 else 'they set'} up the recording, "
                         f"and without --video nothing is recorded (give --video, or leave "
                         f"out {they})")
    if args.video is None and not args.view:
        return None
    from snapfit.video import DEFAULT_CAMERA, DEFAULT_FPS, VideoRecorder, Viewer, check_video_path

    if args.video is not None and args.view:
        raise UsageError("--video and --view: give one of them")
    if args.view:
        return Viewer()
    camera = DEFAULT_CAMERA if args.camera is None else args.camera
    fps = DEFAULT_FPS if args.fps is None else args.fps
    check_video_path(Path(args.video), fps, camera)
    return VideoRecorder(Path(args.video), camera, fps)


def cmd_bench(args: argparse.Namespace) -> int:
    """Benchmark: tick latency (median, p99), real-time factor with the 1 kHz controller
    in the loop, compile time, and the tick as a ratio to an interleaved mj_step
    reference."""
    from snapfit.bench import bench

    figures = bench(Path(args.file), seed=args.seed)
    if args.json:
        print(json.dumps(figures, indent=2))
    else:
        for k, v in figures.items():
            print(f"{k:<28}{v}")
    return EXIT_OK


def cmd_sweep(args: argparse.Namespace) -> int:
    """Run seeds FIRST..FIRST+N-1 of a task in simulation on local processes (or an
    existing Dask cluster with --scheduler), with a progress bar on stderr. Each run's
    summary.json is stored in a NEW folder under --out as soon as the run ends; then
    report.json and report.md with plots (success rate and its 95 % Wilson interval,
    verdict versus truth, cycle times, peak forces, time per state, failure reasons).
    --resume DIR runs only the seeds missing there (a damaged summary is kept aside as
    summary.damaged.json, its traces as trace.damaged.csv and .json, and its seed runs
    again). Exit 0 only if every run succeeded and
    every verdict agrees with the simulator's truth (seated and snapped); 1 otherwise; 2 bad
    input; 130 interrupted."""
    from snapfit.sweep.command import sweep_command

    return sweep_command(args)


# --- operator tools: fmt, schema, explain -----------------------------------------------------



def _write_new(path: str | None, text: str) -> None:
    """Print ``text``, or write it to a file that must not exist yet."""
    if path is None:
        sys.stdout.write(text)
        return
    out = Path(path)
    refuse_existing(out)
    try:
        out.write_text(text, encoding="utf-8")
    except OSError as e:
        raise OutputPathError(path, e.strerror or str(e)) from e
    print(f"wrote {path}", file=sys.stderr)


def cmd_fmt(args: argparse.Namespace) -> int:
    """Convert a task file to the other syntax, or rewrite it in canonical layout. '--to
    task' on a .task file keeps its comments; '--to yaml' writes canonical YAML from the
    parsed task, so YAML comments are NOT kept. The result goes to stdout, or to -o PATH,
    which must not exist yet (an existing file is never overwritten; exit 2)."""
    source = Path(args.file)
    task = dsl.load(source)  # every direction starts from a valid, readable file
    if args.to == "task" and source.suffix in SYNTAX_SUFFIXES["task"]:
        text = dsl.format_task(source.read_text(encoding="utf-8"), args.file)
    elif args.to == "task":
        text = dsl.write_task(task)
    else:
        text = dsl.write_yaml(task)
        # The writer's promise, checked before anything is written: the same task back.
        if dsl.load_text(text, args.file) != task:
            raise InternalError(f"{args.file}: the YAML written would not read back to the "
                                "same task; nothing was written")
    _write_new(args.output, text)
    if not (args.to == "task" and source.suffix in SYNTAX_SUFFIXES["task"]):
        comments = _comment_lines(source.read_text(encoding="utf-8"))
        if comments:
            print(f"note: {args.file}'s comments ({comments} comment line"
                  f"{'s' if comments != 1 else ''}) are not in the {args.to} text written: "
                  "fmt keeps comments only from a .task file to the .task syntax",
                  file=sys.stderr)
    if args.output is not None and \
            Path(args.output).absolute().parent != source.absolute().parent:
        _warn_unfound_files(task, Path(args.output))
    return EXIT_OK


_QUOTED = re.compile(r'"[^"]*"|\'[^\']*\'')
_COMMENT = re.compile(r"(^|\s)#")


def _comment_lines(text: str) -> int:
    """How many lines of a task file's ``text`` hold a comment (``# ...``, alone or after
    the line's text, outside quotes, in either syntax): what a conversion that writes from
    the parsed task drops."""
    return sum(1 for line in text.splitlines() if _COMMENT.search(_QUOTED.sub("", line)))


def _warn_unfound_files(source_task: dsl.Task, written: Path) -> None:
    """``fmt -o`` into another folder keeps the relative paths as written (a snap model,
    an approach profile, an observation model, an arm file), and they are read from the
    new file's folder: warn, at the new file's line, for each that is beside the source
    but not beside the new file. Only where the files are is looked at, never what is in
    them: a conversion does not read models (a broken one is ``check``'s to report)."""
    from dsl.builder.caller import source_line
    from snapfit.model_files import named_files

    new_task = dsl.load(written)  # the text just written: its own positions
    pairs = zip(named_files(source_task), named_files(new_task), strict=False)
    diags = [dsl.Diagnostic(f"{new.what} '{new.written}': no file at {new.path} (the path is "
                            f"taken from {written.parent}; it was {old.path})", new.pos,
                            new.key_path, severity="warning",
                            source_line=source_line(new.pos) if new.exact else "")
             for old, new in pairs if old.path.exists() and not new.path.exists()]
    if not diags:
        return
    for d in relocated(diags, written):
        print(d.render(), file=sys.stderr)
    source = Path(source_task.pos.file if source_task.pos is not None else "")
    print(f"{written}: warning: the task names files relative to its own folder, which "
          f"are beside {source} but not beside {written}: copy them there, or write "
          f"the file beside {source}", file=sys.stderr)


def cmd_schema(args: argparse.Namespace) -> int:
    """Print the JSON Schema (draft 2020-12) of YAML task files, generated from the task
    model and the YAML reader's key tables, with the model's docstrings as descriptions
    (editor help and completion)."""
    from dsl.schema import task_schema

    _write_new(args.output, json.dumps(task_schema(), indent=2) + "\n")
    return EXIT_OK


def cmd_explain(args: argparse.Namespace) -> int:
    """Print a task in words: each chain's frames, links and coordinates (feature or
    uncertain), each state's constraint table (output, mode, setpoint, gain, with units),
    every transition, timeout and failure edge, and the warnings and notes with their
    positions."""
    from snapfit.explain import explain_text
    from snapfit.graph import PICTURE_SUFFIXES, GraphError, write_graph

    picture = Path(args.graph) if args.graph is not None else None
    if picture is None and args.tree_depth is not None:
        raise UsageError("--tree-depth needs --graph PATH: it sets how deep the tree's "
                         "picture is drawn, and without --graph nothing is drawn (give "
                         "--graph, or leave out --tree-depth)")
    if picture is not None:
        # Refuse before any work, so a bad --graph leaves nothing half done.
        if picture.suffix.lower() not in PICTURE_SUFFIXES:
            raise GraphError(f"--graph {args.graph}: the picture is .png or .svg")
        from snapfit.tree_graph import tree_path

        refuse_existing(picture)
        for side, what in ((picture.with_suffix(".mmd"), "the graph's Mermaid text"),
                           (tree_path(picture), "the task sequence tree's picture")):
            if side.exists():  # the user named the picture only: say why this file counts
                raise OutputExistsError(
                    f"--graph {picture}: it also writes {side} ({what}), which exists; "
                    f"nothing is ever overwritten (give the picture another name, or "
                    f"remove {side})")
    task, warnings = _load(args.file)
    if args.tree_depth is not None and task.tree is None:
        raise UsageError(f"--tree-depth: {args.file} has no tree section, so no tree is "
                         f"drawn (leave out --tree-depth; it is for a task sequence tree)")
    from snapfit.model_notes import provenance_notes
    from snapfit.preflight import cap_warnings, preflight

    caps = preflight(task)
    warnings = [*warnings, *cap_warnings(task, caps)]
    text = explain_text(task, warnings, args.file, caps, provenance_notes(task))
    if task.robot.mjcf is not None:
        from snapfit.robot_file import drive_lines

        text += "\n".join(drive_lines(task)) + "\n"
    # The picture first: a write that still fails (a full disk) is then the only output,
    # not an error after the whole explanation.
    written = write_graph(task, picture, args.tree_depth) if picture is not None else ()
    print(text, end="")
    if written:
        print(f"wrote {', '.join(str(p) for p in written)}", file=sys.stderr)
    return EXIT_OK


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=PROG,
        description="Check, run and benchmark snapfit task files (force-controlled assembly).")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    c = add_command(sub, "check", cmd_check, "validate a task file and print a short summary")
    c.add_argument("file", help=TASK_FILE_HELP)
    json_option(c, "the parsed model (the golden-file format)")
    c.add_argument("--strict", action="store_true",
                   help="treat warnings as errors: exit 2 if there is any warning")

    r = add_command(sub, "run", cmd_run, "run a task in simulation",
                    hints={"--vary": _vary_in_run})
    r.add_argument("file", help=TASK_FILE_HELP)
    r.add_argument("--seed", type=parse_seed, default=None,
                   help="seed of the sampled uncertainties and the sensor noise (default 0; "
                   "with --from, the snapshot's)")
    r.add_argument("--out", default=str(DEFAULT_OUT),
                   help="parent folder of the new run folder (default ./runs)")
    json_option(r, "the summary")
    r.add_argument("--until", metavar="STATE",
                   help="stop when STATE is entered and save snapshot.json in the run folder")
    r.add_argument("--from", dest="from_snapshot", metavar="SNAPSHOT",
                   help="resume from a snapshot saved by --until (same seed, same truth)")
    param_option(r)
    misclassify_option(r, "the run's seed: --seed, or the snapshot's with --from")
    r.add_argument("--step", action="store_true",
                   help="pause at each transition: Enter goes on, q stops there")
    _watch_options(r)

    b = add_command(sub, "bench", cmd_bench,
                    "measure the control tick, real-time factor, compile time")
    b.add_argument("file", nargs="?", default="tasks/estop_button.yaml",
                   help="task file (default tasks/estop_button.yaml)")
    b.add_argument("--seed", type=parse_seed, default=0, help="seed of the benchmarked run")
    json_option(b, "the figures")

    w = add_command(sub, "sweep", cmd_sweep,
                    "run many seeds of a task, locally or on a Dask cluster; write a report")
    w.add_argument("file", nargs="?", default=None,
                   help="task file (.yaml or .task); optional with --resume")
    w.add_argument("--seeds", type=parse_count, default=None, help="number of seeds (default 20)")
    w.add_argument("--first-seed", type=parse_seed, default=None, help="first seed (default 0)")
    w.add_argument("--workers", type=parse_workers, default=None,
                   help="local processes (default 2; 1 runs in this process)")
    w.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="run on the Dask cluster whose scheduler is at ADDRESS "
                   "(tcp://HOST:PORT; needs the 'cluster' extra)")
    w.add_argument("--out", default=None,
                   help="parent folder of the new sweep folder (default ./sweeps)")
    w.add_argument("--resume", metavar="DIR", default=None,
                   help="go on with the sweep in DIR: run only its seeds that have no "
                   "summary yet, then write the report")
    w.add_argument("--vary", metavar="NAME=RANGE", action="append", default=None,
                   help="override a declared uncertainty for this sweep, e.g. "
                   "z_u=\"uniform(-10 mm, 10 mm)\", normal(MEAN, STD) or a fixed value; "
                   "repeatable")
    w.add_argument("--traces", action="store_true",
                   help="also keep each run's trace (runs/<seed>/trace.csv, trace.json)")
    json_option(w, "the report")
    param_option(w)
    misclassify_option(w, "each run's own seed, --first-seed onwards")

    f = add_command(sub, "fmt", cmd_fmt,
                    "convert a task file between .task and YAML, or reformat it")
    f.add_argument("file", help=TASK_FILE_HELP)
    f.add_argument("--to", required=True, choices=("task", "yaml"), help="syntax to write")
    output_option(f)

    output_option(add_command(sub, "schema", cmd_schema,
                              "print the JSON Schema of the YAML task format"))

    e = add_command(sub, "explain", cmd_explain,
                    "describe a task: chains, constraints, transitions")
    e.add_argument("file", help=TASK_FILE_HELP)
    e.add_argument("--graph", metavar="PATH", default=None,
                   help="also draw the state graph into PATH (.png or .svg) and write its "
                   "Mermaid text to PATH with the suffix .mmd; neither may exist yet")
    e.add_argument("--tree-depth", type=whole_number(1, "--tree-depth"), default=None,
                   metavar="N", help="with --graph, for a task with a tree: the elements "
                   "drawn along a path of the tree's picture before the rest of a subtree "
                   f"is one box (default {TREE_DEPTH})")

    from snapfit.compare import add_parser as add_compare
    from snapfit.design_command import add_parser as add_design
    from snapfit.learn_approach_command import add_parser as add_learn_approach
    from snapfit.learn_observation_command import add_parser as add_learn_observation
    from snapfit.prepare.command import add_parser as add_prepare
    from snapfit.robot_command import add_parser as add_robot

    learners = add_learn_parser(sub)  # `learn snap`; the other learners add themselves
    add_learn_approach(learners)
    add_learn_observation(learners)
    add_design(sub)
    add_compare(sub)
    add_robot(sub)
    add_prepare(sub)
    return p


def _vary_in_run(value: str | None) -> str:
    """``run --vary``: it was "did you mean --param?", which cannot set an uncertainty.
    Says whose option it is and what fixes an uncertainty's value for one run."""
    name, _, text = (value or "").partition("=")
    name, text = name.strip() or "NAME", text.strip()
    quantity = text if text and "(" not in text else "VALUE"
    typed = f"{name}={text}" if text else f"{name}=RANGE"
    return (f"--vary is an option of sweep, which draws an uncertainty from another range "
            f"for every seed; run samples each uncertainty by its --seed: to run with "
            f"{name} at one value, write `uncertain {name} fixed({quantity})` in the task "
            f"(docs/language.md), or run one seed of a sweep: assembly-run sweep FILE "
            f"--seeds 1 --vary '{typed}'")


def _show_warning(message: Warning | str, category: type[Warning], filename: str,
                  lineno: int, file: object = None, line: str | None = None) -> None:
    """Warnings (the native tick falling back to the VM) as one plain line on stderr."""
    print(f"{PROG}: warning: {message}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    args, unknown = build_parser().parse_known_args(argv)
    if unknown:
        refuse_unknown(args.command_parser, unknown, args.option_hints)
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning
            code: int = args.fn(args)
            sys.stdout.flush()  # here, not at exit: a closed pipe is then caught below
    except BrokenPipeError:
        # The reader stopped reading (| head): not a failure of ours, and no more output.
        # Standard output goes to devnull, or the interpreter's last flush would fail again.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_PIPE_CLOSED
    except TaskFileError as e:
        # A refusal found past the load (the scene, the robot model) is shown at its key.
        file = getattr(args, "file", None)
        _print_diagnostics(relocated(e.diagnostics, file) if isinstance(file, str)
                           else e.diagnostics)
        return EXIT_BAD_INPUT
    except SolverError as e:
        print(f"{args.file}: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except NotWritableError as e:
        # The task holds a value the asked-for syntax cannot say: the user's to change.
        print(f"{args.file}: error: cannot be written as YAML: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except UsageError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        # Ctrl-C: no traceback. A command that keeps something says what in its own line
        # (report_interrupted, the same words) and returns; this is the line of the others.
        return report_interrupted()
    except Exception as e:
        # Everything else is not the user's to fix: one line here, the traceback in a file.
        return _failed(e)
    return code


def _failed(error: Exception) -> int:
    """Report a failure of the simulator or of the program: one line, traceback to a file."""
    from sim import SimError  # the CLI is the top layer: it may name the simulator's errors

    run_dir = error.run_dir if isinstance(error, InternalError) else None
    cause = error.__cause__ if isinstance(error, InternalError) and error.__cause__ else error
    kind = "simulator error" if isinstance(cause, SimError) else "internal error"
    path = write_traceback(error, run_dir)
    print(f"{PROG}: {kind}: {one_line(error)} (traceback in {path}; please report it)",
          file=sys.stderr)
    return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
