"""Ctrl-C (or SIGTERM) during a sweep's runs, taken between runs rather than in one.

A KeyboardInterrupt raised wherever the main thread happens to be loses the runs in
progress: their workers go on (they ignore SIGINT) and write their traces, but no summary
of theirs is stored, and the seeds the pool had queued start after the signal. So while
the runs go on, SIGINT only asks to stop: the pool starts no new run, the runs in
progress finish (at most one episode's time) and their results are handed on as any
other (the sweep stores their summaries), and only then is KeyboardInterrupt raised, at a
point of the pool's choosing. SIGTERM (``kill``, ``timeout``, a batch system ending the
job) asks the same: its default, dying at once, lost the runs whose results were on their
way. A second signal changes nothing (``timeout -s INT`` sends two: to the command and to
its group).
"""

from __future__ import annotations

import signal
import threading
from types import FrameType, TracebackType
from typing import Any

SIGNALS = (signal.SIGINT, signal.SIGTERM)
"""The signals that ask a sweep to stop."""

_DEFAULTS: dict[int, Any] = {signal.SIGINT: signal.default_int_handler,
                             signal.SIGTERM: signal.SIG_DFL}
"""Each signal's handler as Python starts: only that one is replaced (an ignored SIGINT,
as in a background job, or another handler stays as it is)."""


class Interruption:
    """Within ``with Interruption() as stop:``, SIGINT and SIGTERM set :attr:`requested`
    instead of ending the command; :meth:`check` raises KeyboardInterrupt then. Outside the
    main thread, or for a signal whose handler is not Python's default (ignored, as SIGINT
    in a background job, or another handler), the handler is left as it is."""

    def __init__(self) -> None:
        self._requested = threading.Event()
        self._installed: list[int] = []

    @property
    def requested(self) -> bool:
        """Whether SIGINT or SIGTERM came since the ``with`` began."""
        return self._requested.is_set()

    def check(self) -> None:
        """Raise KeyboardInterrupt if a signal came (the runs in progress are done)."""
        if self.requested:
            raise KeyboardInterrupt

    def _note(self, signum: int, frame: FrameType | None) -> None:
        self._requested.set()

    def __enter__(self) -> Interruption:
        if threading.current_thread() is threading.main_thread():
            for signum in SIGNALS:
                if signal.getsignal(signum) is _DEFAULTS[signum]:
                    signal.signal(signum, self._note)
                    self._installed.append(signum)
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        for signum in self._installed:
            signal.signal(signum, _DEFAULTS[signum])
        self._installed = []
