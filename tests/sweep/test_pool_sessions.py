"""The local pool's workers: each in a session of its own, and gone when the sweep is.

A session of its own gives a worker its own CPU share where the kernel schedules by
session (Linux autogroup); it also takes it out of the terminal's hang-up, so the worker
must die with its parent by other means (PR_SET_PDEATHSIG). Both are proved here on a
bare pool with the worker initializer the sweep uses.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from tests.sweep.helpers import ROOT

pytestmark = pytest.mark.skipif(sys.platform != "linux", reason="sessions and prctl: Linux")

_PARENT = """
import os, sys, time
from concurrent.futures import ProcessPoolExecutor
from snapfit.sweep.pool import _start_worker

def ids(_):
    time.sleep(0.3)  # long enough that both workers take items, not the first alone
    return os.getpid(), os.getsid(0)

if __name__ == "__main__":
    with ProcessPoolExecutor(2, initializer=_start_worker) as pool:
        got = list(pool.map(ids, range(12)))
        print(os.getsid(0), *sorted({pid for pid, _ in got}),
              *sorted({sid for _, sid in got}), flush=True)
        time.sleep(60)  # killed here by the test
"""


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split()[2] != "Z"
    except FileNotFoundError:
        return False


def test_workers_have_sessions_of_their_own_and_die_with_the_parent() -> None:
    """Each worker leads its own session (not the parent's); SIGKILL of the parent, which
    the workers cannot see through their queues, still ends them within seconds."""
    proc = subprocess.Popen([sys.executable, "-c", _PARENT], cwd=ROOT, text=True,
                            stdout=subprocess.PIPE, start_new_session=True)
    try:
        assert proc.stdout is not None
        fields = [int(x) for x in proc.stdout.readline().split()]
        parent_sid, rest = fields[0], fields[1:]
        pids, sids = rest[: len(rest) // 2], rest[len(rest) // 2:]
        assert len(pids) == 2
        assert sorted(sids) == sorted(pids)  # a worker's session id is its own pid
        assert parent_sid not in sids
        proc.kill()
        proc.wait(timeout=30)
        deadline = time.monotonic() + 20
        while any(_alive(p) for p in pids) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not any(_alive(p) for p in pids), "a worker outlived its parent"
    finally:
        if proc.poll() is None:
            proc.kill()
        for p in locals().get("pids", []):
            if _alive(p):
                os.kill(p, signal.SIGKILL)
