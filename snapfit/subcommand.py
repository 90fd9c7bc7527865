"""One way to declare a subcommand of ``assembly-run`` and the options several commands share.

A command is its name, the function that runs it and a one-line summary for the command
list; its ``--help`` description is the function's docstring, so what a command does is
written once, where it is done.
"""

from __future__ import annotations

import argparse
import inspect
import math
from collections.abc import Callable, Mapping

from snapfit.local_workers import WORKERS_PER_CPU, max_local_workers, usable_cpus

Command = Callable[[argparse.Namespace], int]
OptionHint = Callable[[str | None], str]
"""What to say of an option a command lacks but another has (``run --vary``), given the
value typed after it (None: none): the near option by spelling would mislead there."""

TASK_FILE_HELP = "task file (.yaml or .task)"


def add_command(sub: argparse._SubParsersAction, name: str, fn: Command,
                summary: str, hints: Mapping[str, OptionHint] | None = None
                ) -> argparse.ArgumentParser:
    """Add subcommand ``name`` to ``sub``: ``summary`` in the command list, ``fn``'s
    docstring as its description, ``fn`` what it runs; ``hints``: what to say of an
    option it lacks that another command has (:data:`OptionHint`)."""
    parser: argparse.ArgumentParser = sub.add_parser(
        name, help=summary, description=inspect.getdoc(fn) or summary)
    # command_parser: the parser an unknown option is reported by (its usage, not the top's)
    parser.set_defaults(fn=fn, command_parser=parser, option_hints=dict(hints or {}))
    return parser


def refuse_unknown(parser: argparse.ArgumentParser, unknown: list[str],
                   hints: Mapping[str, OptionHint] | None = None) -> None:
    """Exit 2 with ``parser``'s usage for options it does not have, each with its hint
    (``hints``, by option) or else the near option where there is one (argparse itself
    reports them with the top usage and no hint)."""
    from dsl.name_suggestions import closest

    # argparse has no public list of a parser's options; _actions is what its help reads.
    options = [o for a in parser._actions for o in a.option_strings if o.startswith("--")]
    shown = []
    rest = list(unknown)
    while rest:
        arg = rest.pop(0)
        option, eq, value = arg.partition("=")
        hint = (hints or {}).get(option)
        if hint is not None:
            if not eq and rest and not rest[0].startswith("-"):  # its value, typed apart
                value = rest.pop(0)
                arg = f"{arg} {value}"
            shown.append(f"{arg} ({hint(value or None)})")
            continue
        near = closest(option, options) if arg.startswith("--") else None
        shown.append(f"{arg} (did you mean {near}?)" if near else arg)
    parser.error(f"unrecognized arguments: {' '.join(shown)}")


def json_option(parser: argparse.ArgumentParser, what: str) -> None:
    """``--json``: print ``what`` as JSON instead of text."""
    parser.add_argument("--json", action="store_true", help=f"print {what} as JSON")


def output_option(parser: argparse.ArgumentParser) -> None:
    """``-o/--output PATH``: write there instead of stdout, never over an existing file."""
    parser.add_argument("-o", "--output", metavar="PATH", default=None,
                        help="write here instead of stdout; refused if PATH exists")


def new_model_option(parser: argparse.ArgumentParser) -> None:
    """``--out MODEL.json``: where a learner writes its model (never over an existing one)."""
    parser.add_argument("--out", required=True, metavar="MODEL.json", help="must not exist")


def whole_number(minimum: int, what: str) -> Callable[[str], int]:
    """An argparse type: a whole number >= ``minimum``; ``what`` names it in the message."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = minimum - 1
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{what} is a whole number >= {minimum}, "
                                             f"not '{text}'")
        return value

    return parse


# Seeds: numpy's SeedSequence takes no negative seeds.
parse_seed = whole_number(0, "a seed")
parse_count = whole_number(1, "a count")


def parse_workers(text: str) -> int:
    """An argparse type: ``--workers``, local processes, 1 .. ``max_local_workers()``."""
    value = parse_count(text)
    if value > max_local_workers():
        raise argparse.ArgumentTypeError(
            f"'{text}' is more local workers than this machine takes: at most "
            f"{max_local_workers()} ({WORKERS_PER_CPU} for each of its {usable_cpus()} "
            f"CPUs; the runs are CPU-bound, one a CPU is fastest, and each worker holds "
            f"~100 MB); for more, run on a Dask cluster (sweep and prepare: --scheduler)")
    return value


def param_option(p: argparse.ArgumentParser) -> None:
    """``--param NAME=VALUE`` (``run``, ``sweep``): a declared parameter's override."""
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="override a parameter the task declares for this run, e.g. "
                        "--param 'contact_force=4 N' (the unit must be the parameter's; "
                        "repeat for several)")


def _probability(text: str) -> float:
    """An argparse type: a probability from 0 to 1."""
    try:
        p = float(text)
    except ValueError:
        p = math.nan
    if not 0.0 <= p <= 1.0:  # also refuses nan
        raise argparse.ArgumentTypeError(f"a probability from 0 to 1, got '{text}'")
    return p


def misclassify_option(p: argparse.ArgumentParser, seeded_by: str) -> None:
    """``--misclassify P`` and ``--no-replan`` (``run``, ``sweep``): testing a tree.
    ``seeded_by``: the command's words for the run's seed, which seeds the swaps
    (``runtime.tree.TreeRouter``: its own stream drawn from the episode's seed)."""
    p.add_argument("--misclassify", type=_probability, default=0.0, metavar="P",
                   help="for testing a tree: swap each observation's label for another of "
                        f"its node's with probability P (seeded by {seeded_by}; default 0)")
    p.add_argument("--no-replan", dest="replan", action="store_false",
                   help="for comparison: a tree does not re-plan on an unplanned or likely "
                        "wrong label (an unplanned one fails the run)")
