"""Ctrl-C during a sweep's runs, taken between runs rather than in one.

A KeyboardInterrupt raised wherever the main thread happens to be loses the runs in
progress: their workers go on (they ignore SIGINT) and write their traces, but no summary
of theirs is stored, and the seeds the pool had queued start after the signal. So while
the runs go on, SIGINT only asks to stop: the pool starts no new run, the runs in
progress finish (at most one episode's time) and their results are handed on as any
other (the sweep stores their summaries), and only then is KeyboardInterrupt raised, at a
point of the pool's choosing. A second SIGINT changes nothing (``timeout -s INT`` sends
two: to the command and to its group).
"""

from __future__ import annotations

import signal
import threading
from types import FrameType, TracebackType


class Interruption:
    """Within ``with Interruption() as stop:``, SIGINT sets :attr:`requested` instead of
    raising KeyboardInterrupt; :meth:`check` raises it then. Outside the main thread, or
    where SIGINT is not Python's default (ignored, as in a background job, or another
    handler), the handler is left as it is."""

    def __init__(self) -> None:
        self._requested = threading.Event()
        self._installed = False

    @property
    def requested(self) -> bool:
        """Whether SIGINT came since the ``with`` began."""
        return self._requested.is_set()

    def check(self) -> None:
        """Raise KeyboardInterrupt if SIGINT came (the runs in progress are done)."""
        if self.requested:
            raise KeyboardInterrupt

    def _note(self, signum: int, frame: FrameType | None) -> None:
        self._requested.set()

    def __enter__(self) -> Interruption:
        if (threading.current_thread() is threading.main_thread()
                and signal.getsignal(signal.SIGINT) is signal.default_int_handler):
            signal.signal(signal.SIGINT, self._note)
            self._installed = True
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if self._installed:
            signal.signal(signal.SIGINT, signal.default_int_handler)
            self._installed = False
