"""``assembly-run learn observation --from DATASET --out MODEL.json [--json]``: fit the
observation model of the task elements to the preparatory trials (docs/observation.md).

Besides the model it writes the transition table as a picture and the clusters' scatter
plots (``PREFIX_transitions.png``, ``PREFIX_clusters.png``; PREFIX defaults to the model's
path without ``.json``), and prints the transition table (or, with ``--json``, the figures).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from dsl.contact_states import state_key
from dsl.name_suggestions import did_you_mean
from dsl.observation_model import ObservationModelError
from learn.errors import ModelError
from learn.observation import fit_observation_model
from learn.peg_dataset import merge_datasets, read_dataset
from snapfit.errors import EXIT_OK, UsageError
from snapfit.observation_report import (
    plot_clusters,
    plot_transition_table,
    summary,
    transition_table_text,
)
from snapfit.outdir import refuse_existing
from snapfit.subcommand import add_command, json_option, new_model_option


def parse_belief(text: str) -> dict[str, float]:
    """``S1=1,S2=1`` (weights, normalised) -> state -> probability."""
    out: dict[str, float] = {}
    for part in text.split(","):
        state, eq, weight = part.partition("=")
        try:
            w = float(weight) if eq else float("nan")
        except ValueError:
            w = float("nan")
        if not state.strip() or not 0 <= w < math.inf:
            raise UsageError(f"--initial-belief: {part!r} is not STATE=WEIGHT (a finite "
                             f"weight >= 0)")
        if state.strip() in out:  # it was added up in silence
            raise UsageError(f"--initial-belief: '{state.strip()}' is given twice")
        out[state.strip()] = w
    total = sum(out.values())
    if total <= 0:
        raise UsageError("--initial-belief: the weights sum to 0")
    return {s: w / total for s, w in out.items() if w > 0}


def add_parser(learn_sub: argparse._SubParsersAction) -> None:
    o = add_command(learn_sub, "observation", cmd_learn_observation,
                    "learn the observation branches of task elements")
    o.add_argument("--from", dest="dataset", required=True, metavar="DATASET",
                   action="append",
                   help="the dataset (snapfit.peg_dataset JSON lines); repeated, the trials "
                   "of all (the same elements, channels and sample period) together")
    new_model_option(o)
    json_option(o, "the figures")
    o.add_argument("--goal", default="S18", help="the goal state (default S18, inserted)")
    o.add_argument("--initial-belief", default=None, metavar="S=W,...",
                   help="the initial concept, overriding the dataset header's")
    o.add_argument("--figures", default=None, metavar="PREFIX",
                   help="write PREFIX_transitions.png and PREFIX_clusters.png (default: "
                   "the model's path without .json)")


def cmd_learn_observation(args: argparse.Namespace) -> int:
    """From the preparatory trials' dataset: per element, the two features (mean or std
    of a channel) that separate the next states best, Ward clusters chosen by the
    distinction rate, a Gaussian per cluster, leave-one-out accuracy and confusion
    matrix, and the transition model; a versioned JSON model."""
    out = Path(args.out)
    prefix = args.figures if args.figures else str(out.with_suffix(""))
    table_png, clusters_png = Path(f"{prefix}_transitions.png"), Path(f"{prefix}_clusters.png")
    refuse_existing(out, table_png, clusters_png)
    belief = parse_belief(args.initial_belief) if args.initial_belief else None
    try:
        data = merge_datasets([read_dataset(Path(d)) for d in args.dataset])
        reached = {t.next_state for t in data.trials}
        if args.goal not in reached:
            # The model was written, and only design refused it ('no trial reached').
            ends = sorted(reached, key=state_key)
            raise UsageError(f"--goal {args.goal}: no trial of the dataset ended there"
                             f"{did_you_mean(args.goal, ends)}; they ended in "
                             f"{', '.join(ends)} (the goal is where an inserted peg is: "
                             f"S18 in the peg-in-hole)")
        model, fits = fit_observation_model(data, args.goal, belief)
    except (ModelError, ObservationModelError) as e:
        raise UsageError(str(e)) from None
    try:
        model.save(out)
    except OSError as e:
        raise UsageError(f"{out}: cannot be written ({e.strerror})") from None
    plot_transition_table(model, table_png)
    plot_clusters(fits, clusters_png)
    if args.json:
        print(json.dumps({**summary(model), "model": str(out),
                          "figures": [str(table_png), str(clusters_png)]}, indent=1))
    else:
        print(transition_table_text(model))
        print(f"wrote {out}, {table_png}, {clusters_png}")
    return EXIT_OK
