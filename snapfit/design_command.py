"""``assembly-run design FILE --observations MODEL [--weights a,b] -o OUT``: design the task
sequence tree from the model's initial concept (docs/observation.md).

OUT ``.json`` gets the tree (:func:`learn.tree_design.tree_document`); OUT ``.task`` or
``.yaml`` a NEW task file, FILE with the tree appended as its ``tree`` section
(:func:`write_tree_section`). The ``.txt`` sibling of OUT gets the indented print, which is
also printed.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
from pathlib import Path
from typing import Any

import dsl
from dsl.contact_states import state_key
from dsl.load import syntax_of
from dsl.name_suggestions import did_you_mean
from dsl.observation_model import ObservationModelError, load
from learn.errors import ModelError
from learn.tree_design import Weights, design, report_figures, tree_document, tree_text
from snapfit.errors import EXIT_OK, UsageError
from snapfit.learn_observation_command import parse_belief
from snapfit.observation_report import plot_tree
from snapfit.outdir import check_plot_path, refuse_existing
from snapfit.subcommand import add_command, json_option

DEFAULT_DEPTH = 8


MADE_BY = "# Designed by assembly-run design"
"""How the comment line on top of a designed tree section starts."""

def _weights(text: str) -> Weights:
    parts = text.split(",")
    try:
        a, b = (float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"two numbers a,b (entropy, steps), not {text!r}"
                                         ) from None
    if not (0 <= a < math.inf and 0 <= b < math.inf and a + b > 0):
        raise argparse.ArgumentTypeError(f"weights must be finite and >= 0, not both 0: "
                                         f"{text!r}")
    return Weights(a, b)


def add_parser(sub: argparse._SubParsersAction) -> None:
    d = add_command(sub, "design", cmd_design,
                    "design a task sequence tree from an observation model")
    d.add_argument("file", help="the task file the tree is for (.task or .yaml)")
    d.add_argument("--observations", required=True, metavar="MODEL",
                   help="the model written by learn observation")
    d.add_argument("--weights", type=_weights, default=Weights(), metavar="a,b",
                   help="entropy and expected-steps weights (default 1,1)")
    d.add_argument("--depth", type=int, default=DEFAULT_DEPTH,
                   help=f"depth bound in elements (default {DEFAULT_DEPTH})")
    d.add_argument("--initial-belief", default=None, metavar="S=W,...",
                   help="start from this belief instead of the model's initial concept")
    d.add_argument("-o", "--out", required=True, metavar="OUT",
                   help="OUT.json: the tree; OUT.task / OUT.yaml: FILE with the tree as its "
                   "tree section (same syntax as FILE); must not exist")
    d.add_argument("--graph", default=None, metavar="PNG",
                   help="also draw the tree into PNG (must not exist)")
    json_option(d, "the figures")


def _made_by(document: dict[str, Any]) -> str:
    d = document["design"]
    belief = ",".join(f"{k}={v:g}" for k, v in document["initial_belief"].items())
    return (f"{MADE_BY} --observations {d['observations']} --initial-belief {belief} --weights "
            f"{d['weights'][0]:g},{d['weights'][1]:g} --depth {d['depth_bound']}: depth "
            f"{d['depth']}, expected elements {d['expected_elements']}, success "
            f"{d['success_probability']}")


def tree_block(document: dict[str, Any], observations: str) -> str:
    """The ``.task`` syntax's ``tree`` block of a designed tree (docs/elements.md, "Trees")."""
    lines = [_made_by(document), f"tree observations {json.dumps(observations)}:"]
    belief = document["initial_belief"]
    lines.append("    belief " + ", ".join(f"{s} {p:.12g}" for s, p in belief.items()))

    def node(n: dict[str, Any], depth: int, prefix: str) -> None:
        lines.append("    " * depth + f"{prefix}{n['element']}:")
        for label, child in n["branches"].items():
            if "result" in child:
                lines.append("    " * (depth + 1) + f"{label} -> {child['result']}")
            else:
                node(child, depth + 1, f"{label} -> ")

    if "result" in document:
        raise UsageError("the designed tree is a single leaf: there is no tree to write")
    node(document, 1, "")
    return "\n".join(lines) + "\n"


def tree_yaml(document: dict[str, Any], observations: str) -> str:
    """The YAML syntax's ``tree`` section of a designed tree."""
    import yaml

    def strip(n: dict[str, Any]) -> dict[str, Any]:
        if "result" in n:
            return {"result": n["result"]}
        return {"element": n["element"],
                "branches": {lab: strip(c) for lab, c in n["branches"].items()}}

    if "result" in document:
        raise UsageError("the designed tree is a single leaf: there is no tree to write")
    section = {"tree": {"observations": observations,
                        "initial_belief": dict(document["initial_belief"]),
                        "root": strip(document)}}
    text: str = yaml.safe_dump(section, sort_keys=False, default_flow_style=False)
    return _made_by(document) + "\n" + text


def tree_span(text: str) -> tuple[int, int] | None:
    """Where the top-level ``tree`` section of a task file's text is (either syntax: its
    first line starts with ``tree`` at column 1, it goes on over the indented and blank
    lines after it), or None."""
    head = re.search(r"^tree\b.*$", text, flags=re.MULTILINE)
    if head is None:
        return None
    # The comment lines an earlier design put on top of it are the section's own (a
    # redesign replaces them, not stacks a new one above).
    start = head.start()
    while start > 0:
        above = text.rfind("\n", 0, start - 1) + 1  # where the line above starts
        if not text[above:start].startswith(MADE_BY):
            break
        start = above
    end = head.end() + 1
    for line in re.finditer(r"^.*(?:\n|$)", text[end:], flags=re.MULTILINE):
        if line.group() and (line.group()[0] in " \t\n"):
            continue
        return start, end + line.start()
    return start, len(text)


def write_tree_section(task_path: Path, document: dict[str, Any], model_path: Path,
                       out: Path) -> None:
    """Write a NEW task file ``out``: the text of ``task_path`` (same syntax) with its
    ``tree`` section replaced by the designed tree (or, without one, the tree appended; the
    file must then be given a transition ``-> tree`` to enter it), naming the observation
    model relative to ``out``'s folder (as the runtime resolves it). Comments and the rest
    of the file are kept as written."""
    syntax = {".task": "task", ".yaml": "yaml", ".yml": "yaml"}[out.suffix]
    if syntax_of(task_path) != syntax:
        raise UsageError(f"{out}: give the tree the syntax of {task_path} (convert with "
                         "assembly-run fmt first)")
    text = task_path.read_text(encoding="utf-8")
    model = os.path.relpath(model_path.absolute(), out.absolute().parent)
    section = tree_block(document, model) if syntax == "task" else tree_yaml(document, model)
    span = tree_span(text)
    if span is None:
        written = text.rstrip("\n") + "\n\n" + section
    else:
        written = text[:span[0]] + section + text[span[1]:]
    try:
        with out.open("x", encoding="utf-8") as f:
            f.write(written)
    except OSError as e:
        raise UsageError(f"{out}: cannot be written ({e.strerror})") from None


def cmd_design(args: argparse.Namespace) -> int:
    """From the initial concept (a belief over contact states), choose at each decision
    node the element of least expected a*entropy + b*steps to the goal over its labels;
    expand until every leaf is the goal alone or the depth bound."""
    out = Path(args.out)
    text_out = out.with_suffix(".txt")
    if args.depth < 1:
        raise UsageError(f"--depth must be >= 1, got {args.depth}")
    if out.suffix not in (".task", ".yaml", ".yml", ".json"):
        raise UsageError(f"-o {out}: the tree is written as .task or .yaml (the task with its "
                         "tree section) or as .json (the tree alone)")
    graph = Path(args.graph) if args.graph else None
    check_plot_path("--graph", graph)
    refuse_existing(out, text_out, graph)
    task = dsl.load(Path(args.file))
    try:
        model = load(Path(args.observations))
    except ObservationModelError as e:
        raise UsageError(str(e)) from None
    # The tree is designed from the elements the task declares, as the runtime re-plans
    # (a task needs to declare only its tree's elements; the model may know more).
    from snapfit.tree_wiring import declared_only

    known = sorted(model.elements)
    model = declared_only(model, task)
    if not model.elements:
        raise UsageError(f"{args.file}: declares none of the elements of {args.observations}"
                         f" ({', '.join(known)}); a tree is designed from the elements "
                         "both have")
    belief = parse_belief(args.initial_belief) if args.initial_belief else model.initial_belief
    tried = {r.initial_state for e in model.elements.values() for r in e.transitions}
    unknown = sorted(set(belief) - tried - {model.goal}, key=state_key)
    if unknown and args.initial_belief:
        starts = sorted(tried, key=state_key)
        raise UsageError(f"--initial-belief: no trial of {args.observations} started from "
                         f"{', '.join(unknown)}{did_you_mean(unknown[0], starts)} (the "
                         f"trials started from {', '.join(starts)}; a tree is designed from "
                         f"where trials started)")
    if not belief:
        raise UsageError(f"{args.observations}: holds no initial concept; give "
                         "--initial-belief S1=1,S2=1,...")
    try:
        root, report = design(model, belief, args.depth, args.weights)
    except (ModelError, ObservationModelError) as e:
        raise UsageError(str(e)) from None
    document = tree_document(root, report, args.weights, args.depth, args.observations)
    text = tree_text(root)
    if out.suffix in (".task", ".yaml", ".yml"):
        write_tree_section(Path(args.file), document, Path(args.observations), out)
    try:
        if out.suffix not in (".task", ".yaml", ".yml"):
            with out.open("x", encoding="utf-8") as f:
                f.write(json.dumps(document, indent=1) + "\n")
        with text_out.open("x", encoding="utf-8") as f:
            f.write(text + "\n")
    except OSError as e:
        raise UsageError(f"{out}: cannot be written ({e.strerror})") from None
    if graph is not None:
        plot_tree(root, graph)
    figures = report_figures(report)
    shown = {"graph": str(graph)} if graph is not None else {}
    if args.json:
        print(json.dumps({**figures, "tree": str(out), "text": str(text_out), **shown},
                         indent=1))
    else:
        print(text)
        print(f"depth {figures['depth']} (bound {args.depth}), expected elements "
              f"{figures['expected_elements']}, success {figures['success_probability']}, "
              f"at the depth bound {figures['depth_bound_probability']}, stuck "
              f"{figures['stuck_probability']}, pruned {figures['pruned_probability']}, "
              f"dead end {figures['dead_probability']}; "
              f"in the goal at the leaves {figures['goal_probability']}")
        print(f"wrote {', '.join(map(str, (out, text_out, *([graph] if graph else []))))}")
    return EXIT_OK
