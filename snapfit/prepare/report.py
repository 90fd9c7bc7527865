"""The preparation's report: reachable states, recipe check, transition table, wall time.

The same lines go to stdout and to ``report.md`` in the folder; ``report.json`` holds the
figures as data.
"""

from __future__ import annotations

import collections
from typing import Any

from snapfit.prepare.elements import ELEMENTS
from snapfit.prepare.session import NAMES, Preparation


def figures(prep: Preparation, backend: str, workers: int, folder: str) -> dict[str, Any]:
    rows = prep.dataset_rows()
    reasons: dict[str, collections.Counter[str]] = {e: collections.Counter() for e in ELEMENTS}
    for r in rows:
        reasons[r["element"]][r["end_reason"]] += 1
    return {
        "folder": folder, "backend": backend, "workers": workers,
        "trials": len(prep.rows), "rows": len(rows),
        "on_intended_state": sum(r["initial_state"] == r["intended_state"] for r in rows),
        "not_run": [{"intended_state": r["intended_state"], "element": r["element"],
                     "seed": r["seed"], "why": r.get("why", "")}
                    for r in prep.rows if r["end_reason"] == "not_run"],
        "wall_s": round(prep.wall_s, 2),
        "trials_per_min": round(60 * len(prep.rows) / prep.wall_s, 1) if prep.wall_s else None,
        "rounds": prep.rounds,
        "initial_concept": prep.concept_counts(),
        "recipe_check": prep.recipe_check(),
        "end_reasons": {e: dict(c.most_common()) for e, c in reasons.items()},
        "transitions": prep.transitions(),
    }


def _counts(c: dict[str, int]) -> str:
    return ", ".join(f"{k} {v}" for k, v in c.items())


def report_lines(f: dict[str, Any]) -> list[str]:
    """The report as Markdown lines (also readable as plain text)."""
    n_concept = sum(f["initial_concept"].values()) or 1
    out = [f"# Preparatory trials: {f['rows']} rows",
           "",
           f"{f['trials']} trials in {f['wall_s']} s on {f['workers']} worker(s) "
           f"({f['backend']}), {f['trials_per_min']} trials/min; "
           f"{f['on_intended_state']} of {f['rows']} started in their recipe's state; "
           f"{len(f['not_run'])} trials' prefix failed (not in the dataset).",
           "",
           "Rounds (the states prepared in each): "
           + "; ".join(", ".join(r) for r in f["rounds"]),
           "",
           "## Initial concept (Downward from S0, declared uncertainty)",
           "",
           "| state | name | trials | share |", "| --- | --- | --- | --- |"]
    out += [f"| {s} | {NAMES.get(s, s)} | {n} | {n / n_concept:.0%} |"
            for s, n in f["initial_concept"].items()]
    out += ["", "## Recipes against the truth (intended -> initial state the truth named)", "",
            "| intended | initial states |", "| --- | --- |"]
    out += [f"| {s} | {_counts(c)} |" for s, c in f["recipe_check"].items()]
    out += ["", "## End reasons", "", "| element | reasons |", "| --- | --- |"]
    out += [f"| {e} | {_counts(c)} |" for e, c in f["end_reasons"].items()]
    out += ["", "## Transitions (initial state x element -> next states, trials)", "",
            "| initial | " + " | ".join(ELEMENTS) + " |",
            "| --- |" + " --- |" * len(ELEMENTS)]
    for s, per in f["transitions"].items():
        out.append(f"| {s} | " + " | ".join(_counts(per.get(e, {})) or "-" for e in ELEMENTS)
                   + " |")
    if f["not_run"]:
        out += ["", "## Trials whose prefix failed", ""]
        out += [f"- {t['intended_state']} {t['element']} seed {t['seed']}: {t['why']}"
                for t in f["not_run"]]
    return out
