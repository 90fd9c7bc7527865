"""A folder given where a sweep folder is wanted, checked once for every command that reads one.

``sweep --resume DIR``, ``compare A B``, ``learn snap --from DIR`` and ``learn approach
--from DIR`` each read a folder ``sweep`` made. Given the folder sweeps are made in (the
``--out`` parent, ``sweeps/``), they said "not a sweep folder (no runs/)" or "no sweep.json
there", which does not say what to give. :func:`check_given_sweep` names the sweep folders
that folder holds, the newest first, as what was probably meant. A folder that is not
there, a file, and a folder with neither a manifest nor ``runs/`` are refused here too, in
one wording for the four; each command's own refusals of a partial or damaged sweep (no
manifest, no runs, no traces) follow it.

Kept light (no numpy, no learner): the CLI's parser reaches the commands that call it.
"""

from __future__ import annotations

import os
from pathlib import Path

from learn.sweep_manifest import MANIFEST
from snapfit.errors import UsageError

SHOWN = 3
"""How many of the sweep folders inside are named."""


class NotASweepFolderError(UsageError):
    """A folder given as a sweep folder holds sweep folders instead (the ``--out`` parent)."""


def _has_manifest(folder: Path) -> bool:
    """Whether ``folder`` holds a sweep's manifest (or something under its name)."""
    return os.path.lexists(folder / MANIFEST)


def _is_sweep(folder: Path) -> bool:
    """Whether ``folder`` looks like a folder ``sweep`` made: its manifest or its runs."""
    return _has_manifest(folder) or (folder / "runs").is_dir()


def _made_at(folder: Path) -> float:
    """When the sweep in ``folder`` was made: its manifest's time (the folder's own changes
    as a resume writes its report), else the folder's."""
    for path in (folder / MANIFEST, folder):
        try:
            return path.stat().st_mtime
        except OSError:
            continue
    return 0.0


def sweeps_in(parent: Path) -> list[Path]:
    """The sweep folders directly in ``parent``, the newest first (none: not readable):
    those with a manifest. A folder with a ``runs/`` but none is taken for a sweep when it
    is given (its own checks say what is missing), but not listed as one: ``run`` makes a
    ``runs/`` too, in a checkout's root, say."""
    try:
        found = [p for p in parent.iterdir() if p.is_dir() and _has_manifest(p)]
    except OSError:
        return []
    return sorted(found, key=lambda p: (_made_at(p), p.name), reverse=True)


WHAT_A_SWEEP_IS = "a folder `assembly-run sweep` made holds its sweep.json and runs/"


def check_given_sweep(folder: Path, given: str) -> None:
    """Refuse, in the same words for every command (``given``: how the command names the
    folder, ``--resume DIR``), a ``folder`` that is not there, is a file, or holds neither a
    manifest nor ``runs/``; one that holds sweep folders instead is refused naming the
    newest of them. A folder that looks like a sweep returns, for the command's own checks
    of what it needs (the manifest, the runs, their traces)."""
    if not os.path.lexists(folder):
        raise NotASweepFolderError(f"{given}: no such folder ({WHAT_A_SWEEP_IS})")
    if not folder.is_dir():
        raise NotASweepFolderError(f"{given}: a file, not a sweep folder ({WHAT_A_SWEEP_IS})")
    if _is_sweep(folder):
        return
    inside = sweeps_in(folder)
    if not inside:
        raise NotASweepFolderError(f"{given}: not a sweep folder: it holds neither sweep.json "
                                   f"nor runs/ ({WHAT_A_SWEEP_IS})")
    head = f"{given}: not a sweep folder, but the folder"
    if len(inside) == 1:
        raise NotASweepFolderError(f"{head} a sweep was made in (sweep --out); did you mean "
                                   f"{inside[0]}?")
    newest = ", ".join(str(p) for p in inside[:SHOWN])
    more = f" (and {len(inside) - SHOWN} older)" if len(inside) > SHOWN else ""
    raise NotASweepFolderError(f"{head} {len(inside)} sweeps were made in (sweep --out); did "
                               f"you mean one of them? the newest: {newest}{more}")


__all__ = ["NotASweepFolderError", "check_given_sweep", "sweeps_in"]
