"""A second Ctrl-C during a sweep abandons the runs in progress at once.

The first asks the sweep to stop once the runs in progress finish (up to an episode's
time); the second, 0.5 s or more later, kills the local workers (or cuts off the run in
this process with one worker): exit 130 at once, the line names the abandoned seeds and
the --resume command, no worker is left, and the abandoned seeds have no summary. The
task holds its approach for 110 s (tests.sweep.helpers.slow_task), so a run in progress
could not have finished in the time the test allows.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from snapfit.sweep.interruption import AGAIN_AFTER_S
from tests.interrupt import popen_interruptible
from tests.sweep.helpers import ROOT, only_folder, slow_task

PROMPT_S = 10.0
"""The most the sweep may take to exit after the second Ctrl-C (it takes well under a
second; a run of the slow task takes 15 s or more)."""


def _children(pid: int) -> list[int]:
    path = Path(f"/proc/{pid}/task/{pid}/children")
    return [int(p) for p in path.read_text().split()] if path.exists() else []


def _gone(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return True
    return state in ("Z", "X")


@pytest.mark.parametrize("workers", [1, 2])
def test_a_second_ctrl_c_abandons_the_runs_in_progress(workers: int, tmp_path: Path) -> None:
    out = tmp_path / "out"
    proc = popen_interruptible([sys.executable, "-m", "snapfit.cli", "sweep",
                                str(slow_task(tmp_path)), "--seeds", "4", "--workers",
                                str(workers), "--out", str(out)], cwd=ROOT,
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        # The runs are under way: the folder is made (and, pooled, the workers forked).
        while time.monotonic() < deadline and not (
                out.exists() and any(out.iterdir())
                and (workers == 1 or len(_children(proc.pid)) == workers)):
            assert proc.poll() is None, "the sweep ended before it could be interrupted"
            time.sleep(0.05)
        time.sleep(1.0)
        pool = _children(proc.pid)
        os.kill(proc.pid, signal.SIGINT)
        time.sleep(AGAIN_AFTER_S + 0.5)
        assert proc.poll() is None, "the first Ctrl-C ended the sweep: no run in progress"
        os.kill(proc.pid, signal.SIGINT)
        t0 = time.monotonic()
        _, err = proc.communicate(timeout=60)
        elapsed = time.monotonic() - t0
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=30)
    assert proc.returncode == 130, err
    assert "Traceback" not in err, err
    assert elapsed < PROMPT_S, (elapsed, err)
    folder = only_folder(out)
    abandoned = "seed 0" if workers == 1 else "seeds 0, 1"
    runs = ("the run in progress was" if workers == 1 else
            f"the {workers} runs in progress were")
    assert ("assembly-run: stopping once the runs in progress finish (interrupt again to "
            "abandon them)") in err, err
    assert (f"assembly-run: interrupted: {runs} abandoned ({abandoned}); 0 of 4 runs stored "
            f"in {folder}; go on with: assembly-run sweep --resume {folder}") in err, err
    assert not list(folder.glob("runs/*/summary.json"))
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and not all(_gone(pid) for pid in pool):
        time.sleep(0.1)
    assert all(_gone(pid) for pid in pool), pool
