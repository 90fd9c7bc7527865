"""Child processes that a test interrupts as Ctrl-C would."""

from __future__ import annotations

import signal
import subprocess
from collections.abc import Sequence
from typing import Any


def popen_interruptible(cmd: Sequence[str], **kwargs: Any) -> subprocess.Popen[str]:
    """``subprocess.Popen(cmd, text=True, **kwargs)`` with SIGINT in the child as a terminal
    gives it: Python's handler, not blocked.

    A child inherits an ignored SIGINT and a blocked one from this process, and a test run
    started in the background of a non-interactive shell has SIGINT ignored (so does
    Python, then): the child would never see the test's SIGINT and run to its end."""
    handler = signal.signal(signal.SIGINT, signal.default_int_handler)
    mask = signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    try:
        return subprocess.Popen(list(cmd), text=True, **kwargs)
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)
        signal.signal(signal.SIGINT, handler)
