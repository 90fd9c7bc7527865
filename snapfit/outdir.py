"""Run folders: a new one for every run, never deleting or overwriting what is there."""

from __future__ import annotations

import contextlib
import os
import tempfile
import time
from pathlib import Path

from snapfit.errors import UsageError

RUN_OUT = "runs"
"""The folder ``assembly-run run`` makes its run folders in without ``--out``."""


class OutDirError(UsageError):
    """``--out`` cannot hold run folders (it is a file, or cannot be created)."""


class OutputExistsError(UsageError):
    """A file a command is to write exists already: nothing the user had is overwritten."""


class OutputPathError(UsageError):
    """A file a command is to write cannot be (a missing folder, no permission)."""

    def __init__(self, path: str, reason: str) -> None:
        self.path = path
        super().__init__(f"cannot write {path}: {reason}")


def refuse_existing(*paths: Path | str | None) -> None:
    """Fail, before any work, if one of the files a command will write exists, or has no
    folder to go in, or one that takes no new file (``None``: an output not asked for).
    Without this a long fit would end on its write, and ``explain --graph /proc/x.png``
    printed the whole explanation before it failed."""
    for path in paths:
        if path is None or not str(path):
            continue
        if Path(path).exists():
            raise OutputExistsError(f"{path}: exists; nothing is ever overwritten (give a new "
                                    "file name)")
        folder = Path(path).parent
        if not folder.is_dir():
            raise OutputPathError(str(path), f"No such file or directory (no folder {folder}: "
                                  "make it first, or give another path)")
        _refuse_unwritable(str(path), folder)


def _refuse_unwritable(path: str, folder: Path) -> None:
    """Refuse a ``folder`` that takes no new file. For a user other than root,
    ``os.access`` tells, and nothing is made; root it always lets write, so for root (and
    where ``geteuid`` is unknown) a new file is made and removed: the one test that holds
    for root, a read-only mount and ``/proc`` alike. ``mkstemp`` never takes an existing
    name, so nothing there is touched; in a folder that takes files but lets none be
    removed (append-only) the empty probe stays, and the command goes on: it can write."""
    geteuid = getattr(os, "geteuid", None)
    if geteuid is not None and geteuid() != 0:
        if not os.access(folder, os.W_OK | os.X_OK):
            raise OutputPathError(path, f"the folder {folder} takes no new file (not "
                                  "writable for you: no permission, or a read-only mount); "
                                  "give a path in a folder you can write")
        return
    try:
        fd, probe = tempfile.mkstemp(prefix=".assembly-run-probe-", dir=folder)
    except OSError as e:
        raise OutputPathError(path, f"the folder {folder} takes no new file "
                              f"({e.strerror or e}); give a path in a folder you can "
                              "write") from e
    with contextlib.suppress(OSError):
        os.close(fd)
    with contextlib.suppress(OSError):
        os.unlink(probe)


PLOT_SUFFIXES = (".png", ".svg", ".pdf")
"""The picture formats a plot is written in, by the file's suffix (matplotlib's)."""


def check_plot_path(option: str, path: Path | str | None) -> None:
    """Refuse, before any work, a plot file whose suffix names no picture format (a
    ``.txt`` was matplotlib's error after the other outputs were written)."""
    if path is not None and Path(path).suffix.lower() not in PLOT_SUFFIXES:
        raise OutputPathError(str(path), f"{option} draws a picture: give a file ending in "
                              f"{', '.join(PLOT_SUFFIXES)}")


def check_out_parent(parent: Path) -> None:
    """Fail early, before a run, if ``parent`` cannot hold run folders."""
    if parent.exists() and not parent.is_dir():
        raise OutDirError(f"--out {parent} is a file; give a folder (a new run folder is made "
                          "inside it)")


def new_run_dir(parent: Path, label: str) -> Path:
    """Create and return ``parent/<label>-<UTC time>[-k]``; an existing folder is never reused.

    ``mkdir(exist_ok=False)`` makes the claim atomic, so two runs started in the same second
    (or on a process pool) get different folders.
    """
    check_out_parent(parent)
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise OutDirError(f"cannot make the folder {parent}: {e.strerror or e}") from e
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
