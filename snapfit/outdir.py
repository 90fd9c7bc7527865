"""Run folders: a new one for every run, never deleting or overwriting what is there."""

from __future__ import annotations

import time
from pathlib import Path


def new_run_dir(parent: Path, label: str) -> Path:
    """Create and return ``parent/<label>-<UTC time>[-k]``; an existing folder is never reused.

    ``mkdir(exist_ok=False)`` makes the claim atomic, so two runs started in the same second
    (or on a process pool) get different folders.
    """
    parent.mkdir(parents=True, exist_ok=True)
    stamp = time.strftime("%Y%m%d-%H%M%S", time.gmtime())
    base = f"{label}-{stamp}"
    for k in range(1000):
        candidate = parent / (base if k == 0 else f"{base}-{k}")
        try:
            candidate.mkdir()
        except FileExistsError:
            continue
        return candidate
    raise FileExistsError(f"could not find a free run folder under {parent}")
