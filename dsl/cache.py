"""Where snapfit keeps what it builds once per machine: compiled ticks, parser tables.

``$SNAPFIT_CACHE`` if set, else ``$XDG_CACHE_HOME/snapfit``, else ``~/.cache/snapfit``.
Everything in it is rebuilt when missing, so the folder may be deleted at any time.
"""

from __future__ import annotations

import os
from pathlib import Path


def cache_dir() -> Path:
    """The cache folder: ``$SNAPFIT_CACHE``, else ``$XDG_CACHE_HOME/snapfit``."""
    env = os.environ.get("SNAPFIT_CACHE")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "snapfit"
