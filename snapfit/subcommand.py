"""One way to declare a subcommand of ``assembly-run`` and the options several commands share.

A command is its name, the function that runs it and a one-line summary for the command
list; its ``--help`` description is the function's docstring, so what a command does is
written once, where it is done.
"""

from __future__ import annotations

import argparse
import inspect
from collections.abc import Callable

Command = Callable[[argparse.Namespace], int]

TASK_FILE_HELP = "task file (.yaml or .task)"


def add_command(sub: argparse._SubParsersAction, name: str, fn: Command,
                summary: str) -> argparse.ArgumentParser:
    """Add subcommand ``name`` to ``sub``: ``summary`` in the command list, ``fn``'s
    docstring as its description, ``fn`` what it runs."""
    parser: argparse.ArgumentParser = sub.add_parser(
        name, help=summary, description=inspect.getdoc(fn) or summary)
    parser.set_defaults(fn=fn)
    return parser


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
