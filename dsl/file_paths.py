"""A path a task file names (a model, an arm file), with ``~`` expanded where it can be."""

from __future__ import annotations

import os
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


def beside_task(written: str, task_file: str | None) -> Path:
    """The file a task names (a model, an arm file): ``~`` expanded, a relative path taken
    from the folder of ``task_file`` (the working folder for a task read from no file),
    made absolute and normalised lexically (``sub/../models/a.json`` is ``models/a.json``,
    as a shell's ``cd`` takes ``..``), so the path an error shows is the path read."""
    path = expanded(written)
    if not path.is_absolute() and task_file:
        path = Path(task_file).parent / path
    return Path(os.path.normpath(path.absolute()))


__all__ = ["beside_task", "expanded"]
