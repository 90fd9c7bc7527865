"""A path a task file names (a model, an arm file), with ``~`` expanded where it can be."""

from __future__ import annotations

from pathlib import Path


def expanded(written: str | Path) -> Path:
    """``Path(written).expanduser()``, or the path as written when the home it names is
    unknown (``~nosuchuser/x.json``, or no HOME): it is then not found, and said so, where
    ``expanduser`` would raise RuntimeError."""
    path = Path(written)
    try:
        return path.expanduser()
    except RuntimeError:
        return path


__all__ = ["expanded"]
