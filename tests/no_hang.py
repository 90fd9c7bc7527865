"""A bound on a call that would block for ever if it went wrong (a FIFO opened for reading
waits for a writer that never comes): the test then fails instead of hanging the run."""

from __future__ import annotations

import os
import signal
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from types import FrameType

import pytest

import dsl.trace_csv


class Hung(AssertionError):
    """The call under :func:`within` did not return in time."""


@contextmanager
def within(seconds: int) -> Iterator[None]:
    """Fail with :class:`Hung` if the block takes more than ``seconds`` (SIGALRM: the main
    thread only; a blocked ``open`` is interrupted, and the handler's exception ends it)."""

    def too_slow(signum: int, frame: FrameType | None) -> None:
        raise Hung(f"still blocked after {seconds} s (a pipe opened, not refused first?)")

    previous = signal.signal(signal.SIGALRM, too_slow)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def spoiled_trace(path: Path, kind: str, monkeypatch: pytest.MonkeyPatch) -> str:
    """Make the ``trace.csv`` at ``path`` a FIFO (``kind`` "pipe") or, by lowering
    ``dsl.trace_csv.MAX_TRACE_BYTES`` under its size, too large; the words its refusal
    must say."""
    if kind == "pipe":
        path.unlink()
        os.mkfifo(path)
        return "not a regular file (a pipe or a device is never read)"
    size = path.stat().st_size
    monkeypatch.setattr(dsl.trace_csv, "MAX_TRACE_BYTES", size - 1)
    return f"{size:,} bytes, more than the {size - 1:,} a trace may have"
