"""A bound on a call that would block for ever if it went wrong (a FIFO opened for reading
waits for a writer that never comes): the test then fails instead of hanging the run."""

from __future__ import annotations

import signal
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType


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
