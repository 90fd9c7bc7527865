"""SYNTHETIC peg-in-hole trials for the observation and design tests (not simulated).

A made-up world in the dataset's format: from the concept {S1, S2, S4, S12}, Downward
inserts from S4, S12, S7 and S8 and stays put on S1 and S2; Right slides S1 onto the left
rim (S7), Left slides S2 onto the right rim (S8); every other move stays put. Each outcome's
series are noisy constant levels whose means depend on the element and the next state, so
the right features and clusters are known: the tests check the learner finds them.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from dsl.observation_model import ObservationModel

CONCEPT = {"S1": 0.25, "S2": 0.25, "S4": 0.25, "S12": 0.25}
STATES = ("S1", "S2", "S4", "S12", "S7", "S8")
ELEMENTS = ("Downward", "Left", "Right")
CHANNELS = ("Fy", "Fz", "Mtheta")


def next_state(element: str, state: str) -> str:
    if element == "Downward":
        return "S18" if state in ("S4", "S12", "S7", "S8") else state
    if element == "Right" and state == "S1":
        return "S7"
    if element == "Left" and state == "S2":
        return "S8"
    return state


def levels(element: str, initial: str, nxt: str) -> tuple[float, float, float]:
    """Mean Fy, Fz [N], Mtheta [N m] of one outcome: "stayed put" pushes hard in z, an
    insertion drops the force, a slide onto a rim shows a side force."""
    if nxt == "S18":
        return (0.0, -1.0, 0.0)
    if nxt == initial:
        return (0.5, -10.0, 0.05)
    return (4.0 if element == "Right" else -4.0, -5.0, 0.2)


def trial(element: str, state: str, seed: int, noise: float = 0.3,
          samples: int = 50) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    nxt = next_state(element, state)
    means = levels(element, state, nxt)
    # The Fy level varies from trial to trial (the part's position); within a trial the
    # samples scatter around it.
    level = np.array(means) + rng.normal(0.0, noise, 3) * np.array([1.0, 1.0, 0.01])
    series = {c: (level[k] + rng.normal(0.0, noise, samples) * (0.01 if c == "Mtheta" else 1))
              .tolist() for k, c in enumerate(CHANNELS)}
    return {"element": element, "seed": seed, "intended_state": state,
            "initial_state": state, "next_state": nxt, "end_reason": "step",
            "series": series, "duration_s": samples * 0.002}


def header(concept: dict[str, float] | None = CONCEPT) -> dict[str, Any]:
    h: dict[str, Any] = {"format": "snapfit.peg_dataset", "version": 1, "task": "synthetic",
                         "note": "SYNTHETIC: made-up levels, not simulated "
                         "(tests/learn/synthetic_peg.py)",
                         "elements": list(ELEMENTS), "channels": list(CHANNELS),
                         "sample_period_s": 0.002}
    if concept is not None:
        h["initial_concept"] = concept
    return h


def write_dataset(path: Path, per_pair: int = 8, seed: int = 0,
                  concept: dict[str, float] | None = CONCEPT, noise: float = 0.3,
                  samples: int = 50, digits: int = 6) -> Path:
    lines = [json.dumps(header(concept))]
    n = 0
    for element in ELEMENTS:
        for state in STATES:
            for _ in range(per_pair):
                t = trial(element, state, seed * 100_000 + n, noise, samples)
                t["series"] = {c: [round(v, digits) for v in vs]
                               for c, vs in t["series"].items()}
                lines.append(json.dumps(t))
                n += 1
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def fitted_model(folder: Path, per_pair: int = 8) -> ObservationModel:
    """The observation model fitted to :func:`write_dataset`'s trials written into
    ``folder`` (the fixture the learning tests share)."""
    from learn.observation import fit_observation_model
    from learn.peg_dataset import read_dataset

    return fit_observation_model(read_dataset(write_dataset(folder / "trials.jsonl",
                                                            per_pair=per_pair)))[0]
