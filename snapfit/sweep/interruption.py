"""Ctrl-C (or SIGTERM) during a sweep's runs: the first asks to stop between runs, a second
abandons the runs in progress.

A KeyboardInterrupt raised wherever the main thread happens to be loses the runs in
progress: their workers go on (they ignore SIGINT), but no summary of theirs is stored,
and the seeds the pool had queued start after the signal. So while the runs go on, the
first SIGINT only asks to stop: the pool starts no new run, the runs in progress finish
(at most one episode's time) and their results are handed on as any other (the sweep
stores their summaries), and only then is KeyboardInterrupt raised, at a point of the
pool's choosing. SIGTERM (``kill``, ``timeout``, a batch system ending the job) asks the
same: its default, dying at once, lost the runs whose results were on their way.

A second signal, :data:`AGAIN_AFTER_S` or more after the first, abandons the runs in
progress: :class:`RunsAbandoned` is raised at once, wherever the pool waits for them or a
run goes on in this process, so the pool ends its workers and every result already in
hand is handed on first (:meth:`Interruption.shielded`). One sooner is the same request:
``timeout`` sends its signal twice at once (to the command, then to its group).
"""

from __future__ import annotations

import contextlib
import os
import signal
import threading
import time
from collections.abc import Iterator
from types import FrameType, TracebackType
from typing import Any

from snapfit.errors import PROG

SIGNALS = (signal.SIGINT, signal.SIGTERM)
"""The signals that ask a sweep to stop."""

AGAIN_AFTER_S = 0.5
"""A signal this long [s] or longer after the first abandons the runs in progress; one
sooner is the same request again (``timeout`` sends two at once; a person's second Ctrl-C
comes later)."""

_DEFAULTS: dict[int, Any] = {signal.SIGINT: signal.default_int_handler,
                             signal.SIGTERM: signal.SIG_DFL}
"""Each signal's handler as Python starts: only that one is replaced (an ignored SIGINT,
as in a background job, or another handler stays as it is)."""

_STOPPING = (f"\n{PROG}: stopping once the runs in progress finish (interrupt again to "
             "abandon them)\n").encode()


class RunsAbandoned(KeyboardInterrupt):
    """A second interruption: the runs in progress were abandoned, not stored. ``seeds``:
    theirs, as the pool that ran them fills it in (empty until then)."""

    def __init__(self) -> None:
        super().__init__()
        self.seeds: list[int] = []


class Interruption:
    """Within ``with Interruption() as stop:``, a first SIGINT or SIGTERM sets
    :attr:`requested` instead of ending the command (:meth:`check` raises
    KeyboardInterrupt then); a second raises :class:`RunsAbandoned` (module docstring).
    Outside the main thread, or for a signal whose handler is not Python's default
    (ignored, as SIGINT in a background job, or another handler), the handler is left as
    it is."""

    def __init__(self) -> None:
        self._requested = threading.Event()
        self._first_at = 0.0
        self._abandon = False
        self._shielded = False
        self._installed: list[int] = []

    @property
    def requested(self) -> bool:
        """Whether SIGINT or SIGTERM came since the ``with`` began."""
        return self._requested.is_set()

    def check(self) -> None:
        """Raise KeyboardInterrupt if a signal came (the runs in progress are done)."""
        if self.requested:
            raise KeyboardInterrupt

    @contextlib.contextmanager
    def shielded(self) -> Iterator[None]:
        """While results are in hand (handed on, stored by the sweep): a second signal
        waits for the end of the block, where it raises :class:`RunsAbandoned`, so a
        finished run is never lost to it, nor its summary cut short."""
        self._shielded = True
        try:
            yield
        finally:
            self._shielded = False
        if self._abandon:
            raise RunsAbandoned

    def _note(self, signum: int, frame: FrameType | None) -> None:
        if not self.requested:
            self._first_at = time.monotonic()
            self._requested.set()
            # os.write, not print: this may run while the main thread is writing to stderr.
            with contextlib.suppress(OSError):
                os.write(2, _STOPPING)
            return
        if time.monotonic() - self._first_at < AGAIN_AFTER_S:
            return
        self._abandon = True
        if not self._shielded:
            raise RunsAbandoned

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
