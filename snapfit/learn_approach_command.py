"""``assembly-run learn approach``: fit the approach model to a sweep; write the fast task.

The arm's effective mass at the tool (``--effective-mass``, default
:data:`EFFECTIVE_MASS_KG`) is the largest of 1 / (u^T J M^-1 J^T u) over the world axes u at
the e-stop task's search poses (MuJoCo's mass matrix and flange Jacobian of the built-in
UR5e-class arm: 4.0 kg along x, 2.3 kg along y, 3.2 kg along z; docs/approach.md).
"""

from __future__ import annotations

import argparse
import math
import os
import shlex
import sys
from pathlib import Path

import dsl
from dsl.file_paths import expanded
from dsl.load import SYNTAX_SUFFIXES
from dsl.model import Task
from learn.approach import (
    MIN_CONTACTS,
    ApproachFit,
    ended_on_guard,
    learn_approach,
    save_model,
)
from learn.approach_task import profiled_task_text
from learn.errors import ModelError
from learn.sample_size import SHIPPED_APPROACH_MODEL_RUNS, few_note
from learn.sweep_manifest import MANIFEST, unrun_note
from runtime.snap_models import model_path, model_refs
from snapfit.errors import EXIT_OK, UsageError
from snapfit.outdir import refuse_existing
from snapfit.subcommand import add_command, new_model_option
from snapfit.sweep.given_folder import check_given_sweep

EFFECTIVE_MASS_KG = 4.0


def yaml_twin(task: dsl.Task, task_path: str, command: str) -> str:
    """The canonical YAML of the profiled task, with a header saying how it is remade."""
    header = (f"# The YAML twin of {Path(task_path).name}, GENERATED with it by\n"
              f"#   {command}\n# do not edit; remake both together.\n")
    return header + dsl.write_yaml(task)


def add_parser(learn_sub: argparse._SubParsersAction) -> None:
    a = add_command(learn_sub, "approach", cmd_learn_approach,
                    "learn where guarded searches make contact; a fast speed profile")
    a.add_argument("--from", dest="sweep", required=True, metavar="SWEEP_DIR")
    new_model_option(a)
    a.add_argument("--k-sigma", type=float, default=2.0,
                   help="region margin in standard deviations (default 2)")
    a.add_argument("--speed-factor", type=float, default=2.0,
                   help="fast speed at most this times the slow one (default 2: at 4 the "
                   "e-stop task's fast slide lost 7 of 100 seeds; docs/approach.md)")
    a.add_argument("--effective-mass", type=float, default=EFFECTIVE_MASS_KG,
                   metavar="KG", help=f"arm's effective mass at the tool (default "
                   f"{EFFECTIVE_MASS_KG})")
    a.add_argument("--search", action="append", default=None, metavar="STATE",
                   help="fit only this search state (repeatable; default: every guarded "
                   "search, a pull test such as lift included)")
    a.add_argument("--task", default=None, help="the task to give the profiles to")
    a.add_argument("--write-task", default=None, metavar="PATH",
                   help="write the profiled task here (.task; must not exist)")
    a.add_argument("--write-yaml", default=None, metavar="PATH",
                   help="also write the profiled task's YAML twin here (.yaml or .yml, in "
                   "--write-task's folder; must not exist; needs --write-task)")


def _refuse_other_suffixes(args: argparse.Namespace) -> None:
    """The written files' syntax is fixed, and a task file's suffix picks the syntax it is
    read in (:data:`dsl.load.SYNTAX_SUFFIXES`): ``.task`` text in ``w.yaml`` was written,
    and ``check`` then refused it as YAML."""
    for option, path, syntax in (("--write-task", args.write_task, "task"),
                                 ("--write-yaml", args.write_yaml, "yaml")):
        suffixes = SYNTAX_SUFFIXES[syntax]
        if path is not None and Path(path).suffix not in suffixes:
            raise UsageError(f"{option} {path}: it is written in the "
                             f"{'.task syntax' if syntax == 'task' else 'YAML syntax'}, and a "
                             "task file is read in the syntax its suffix picks; give a path "
                             f"ending in {' or '.join(suffixes)}")


def _refuse_unfound_models(task: Task, option: str, written: Path, write_task: Path,
                           out: Path) -> None:
    """The profiled task (and its YAML twin, the same task) keeps the source's
    ``snap(model="...")`` as written and names the approach model relative to
    ``write_task``'s folder, so the files it names are read from the folder of the file
    ``written`` (``option``'s): refuse, before any work, a folder where the source's snap
    models are not, or, for the twin, one other than ``write_task``'s (the approach model
    would not be found): the file would not pass ``check``."""
    folder = written.absolute().parent
    lost = sorted({r.keyword.value for r in model_refs(task)
                   if model_path(task, r.keyword.value).is_file()
                   and not (folder / expanded(r.keyword.value)).is_file()})
    if lost:
        raise UsageError(f"{option} {written}: the task names snap model "
                         f"{', '.join(lost)} relative to its own folder, and {folder} has "
                         "none; write the profiled task beside the source task, or copy the "
                         "model files there first")
    if folder != write_task.absolute().parent:
        named = os.path.relpath(out.absolute(), write_task.absolute().parent)
        raise UsageError(f"{option} {written}: the YAML twin names the approach model as "
                         f"the task does ({Path(named).as_posix()}, relative to its own "
                         f"folder), which from {folder} is not --out {out}; write it in "
                         f"--write-task's folder, {write_task.absolute().parent}")


def cmd_learn_approach(args: argparse.Namespace) -> int:
    """Read a sweep made with --traces, record where each guarded search (a velocity
    move ending on a force condition) made contact, fit mean, std, min/max, and write a
    versioned JSON model with a speed profile per search: fast outside the expected
    contact region, the search's own slow speed inside it. With --task and --write-task,
    also write a NEW .task file whose searches name it (move ... profile "MODEL.json")."""
    out = Path(args.out)
    if (args.task is None) != (args.write_task is None):
        raise UsageError("--task and --write-task go together")
    if args.write_yaml is not None and args.write_task is None:
        raise UsageError("--write-yaml needs --write-task (the YAML is that task's twin)")
    _refuse_other_suffixes(args)
    refuse_existing(out, args.write_task, args.write_yaml)
    _refuse_one_path_twice(out, args.write_task, args.write_yaml)
    check_given_sweep(Path(args.sweep), f"--from {args.sweep}")
    # Written so that NaN fails each (it passed 'not <= 0' and made a model of NaNs).
    for option, value, fits, rule in (
            ("--effective-mass", args.effective_mass, 0 < args.effective_mass < math.inf,
             "a mass in kg above 0"),
            ("--speed-factor", args.speed_factor, 1 <= args.speed_factor < math.inf,
             "at least 1 (the fast speed over the slow one)"),
            ("--k-sigma", args.k_sigma, 0 <= args.k_sigma < math.inf,
             "at least 0 (the margin in standard deviations)")):
        if not fits:
            raise UsageError(f"{option} {value:g}: it is {rule}, a finite number")
    task = dsl.load(Path(args.task)) if args.task is not None else None
    if task is not None:
        for option, path in (("--write-task", args.write_task),
                             ("--write-yaml", args.write_yaml)):
            if path is not None:
                _refuse_unfound_models(task, option, Path(path), Path(args.write_task), out)
    try:
        fit = learn_approach(args.sweep, args.effective_mass, args.k_sigma,
                             args.speed_factor, searches=args.search)
    except ModelError as e:  # the sweep folder cannot be read as training data
        raise UsageError(str(e)) from None
    model = fit.model
    for line in _fit_notes(fit, args.sweep):
        print(line, file=sys.stderr)
    if task is not None and not fit.ran.reads_as(task):
        print(f"warning: --task {args.task} is not the task the sweep ran (the text of "
              f"{fit.ran.text.file} that {Path(args.sweep) / MANIFEST} keeps): the profiles "
              "are learned on that design, not this one; give --task the file the sweep "
              f"ran, or sweep {args.task} with --traces and learn from that sweep",
              file=sys.stderr)
    # The profiled task is made (and read back) before anything is written: a task the
    # profiles do not fit leaves no model behind.
    written = _profiled_texts(args, task, model, out) if task is not None else None
    save_model(model, out)
    for name, p in model["profiles"].items():
        phase = (f"fast {abs(p['fast_speed']) * 1e3:.1f} mm/s until {p['output']} = "
                 f"{p['edge'] * 1e3:.2f} mm" if p["fast"] else "no fast phase")
        print(f"{name}: contacts {p['contact_mean'] * 1e3:.2f} +- "
              f"{p['contact_std'] * 1e3:.2f} mm over {p['runs']} runs; {phase}")
        if (note := few_note(int(p["runs"]), "contacts", f"{name}'s profile is "
                             "fitted", SHIPPED_APPROACH_MODEL_RUNS)) is not None:
            print(note, file=sys.stderr)
    print(f"wrote {out}")
    for path, text in written or []:
        Path(path).write_text(text, encoding="utf-8")
        print(f"wrote {path}")
    return EXIT_OK


def _fit_notes(fit: ApproachFit, sweep: str) -> list[str]:
    """The notes on what the fit left out: the seeds of the sweep with no run (an
    interrupted sweep: the runs it stored are used, as ``learn snap`` uses them), and each
    search fitted on no profile, with why."""
    runs = len(fit.model["seeds"])
    notes = []
    if fit.unrun:
        asked = len(set(fit.ran.seeds))
        notes.append(unrun_note(sweep, len(fit.unrun), asked,
                                f"the profiles are fitted on the other {runs}"))
    notes += [f"note: {c.search.state} is not fitted: fewer than {MIN_CONTACTS} contacts on "
              f"its guard ({ended_on_guard(c, runs)})" for c in fit.skipped]
    return notes


def _refuse_one_path_twice(*paths: Path | str | None) -> None:
    """Two outputs named by one path would leave only the last one written."""
    given = [Path(p).absolute() for p in paths if p is not None]
    if len(set(given)) < len(given):
        raise UsageError("--out, --write-task and --write-yaml name the same file: give each "
                         "output its own path")


def _remake_command(args: argparse.Namespace, out: Path) -> str:
    """The command the written files' headers name: this one, its paths as typed (so that
    in another checkout of the same project it remakes that checkout's files), and where
    a path is relative, the folder it was typed in as a trailing shell comment (a relative
    ``--from`` alone named the sweep only from a folder the header did not say)."""
    paths = [("--from", args.sweep), ("--out", out)]
    settings = ["--k-sigma", f"{args.k_sigma:g}", "--speed-factor", f"{args.speed_factor:g}",
                "--effective-mass", f"{args.effective_mass:g}",
                *[x for st in args.search or [] for x in ("--search", st)]]
    written = [("--task", args.task), ("--write-task", args.write_task),
               *([("--write-yaml", args.write_yaml)] if args.write_yaml else [])]
    words = [*(x for pair in paths for x in pair), *settings,
             *(x for pair in written for x in pair)]
    command = "assembly-run learn approach " + " ".join(shlex.quote(str(a)) for a in words)
    if any(not os.path.isabs(path) for _, path in [*paths, *written]):
        command += f"  # run in {shlex.quote(os.getcwd())}"
    return command


def _profiled_texts(args: argparse.Namespace, task: Task, model: dict[str, object],
                    out: Path) -> list[tuple[str, str]]:
    """(path, text) of the profiled ``task`` (``--task``, read once by the caller) and its
    YAML twin, each read back; UsageError if the task does not take the model's profiles."""
    command = _remake_command(args, out)
    stem = Path(args.write_task).stem
    # The task names the model relative to its own folder (as it reads it back).
    named = Path(os.path.relpath(out.absolute(), Path(args.write_task).absolute().parent))
    try:
        # The header names the model as the command does, as typed (its "run in" comment
        # says the folder a relative one is from), not by the absolute path of this checkout.
        text = profiled_task_text(task, model, str(out), command, named.as_posix(),
                                  name=stem if stem.isidentifier() else None)
    except ModelError as e:  # the sweep's searches are not this task's
        raise UsageError(f"--task {args.task}: {e}; nothing was written") from None
    profiled = dsl.load_text(text, args.write_task, syntax="task")  # it must read back
    texts = [(str(args.write_task), text)]
    if args.write_yaml is not None:
        yaml_text = yaml_twin(profiled, args.write_task, command)
        if dsl.load_text(yaml_text, args.write_yaml, syntax="yaml") != profiled:
            raise UsageError(f"{args.write_yaml}: the YAML would not read back to the "
                             "same task; nothing was written")
        texts.append((str(args.write_yaml), yaml_text))
    return texts
