"""Where a sweep's episodes run: this machine's processes, or an existing Dask cluster.

Both yield each run's summary the moment it finishes (in finishing order, not seed order),
so the caller can store it at once: a sweep that is stopped keeps every finished run.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import signal
import sys
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from dsl.errors import SnapfitError
from snapfit.local_workers import max_local_workers
from snapfit.sweep.interruption import Interruption, RunsAbandoned
from snapfit.sweep.job import run_seed

_PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


class SweepPoolError(SnapfitError):
    """The workers could not be reached or died; the runs finished so far are stored."""


def _start_worker() -> None:
    """In each worker: Ctrl-C is the parent's to handle (it stores what finished and says
    how to resume); a worker ends with the pool, without a traceback of its own.

    Each worker also starts a session of its own (``os.setsid``). Where the kernel
    schedules by session (Linux autogroup, ``/proc/sys/kernel/sched_autogroup_enabled``),
    all processes of one session share ONE fair share of the CPU against the other
    sessions, so on a busy machine the workers of a pool forked in the caller's session
    got no more CPU together than one worker alone (docs/sweeps.md, "Throughput"). In
    sessions of their own they are scheduled like Dask workers started in terminals of
    their own: one share each. Out of the caller's session they no longer get its
    hang-up, so on Linux each asks the kernel for SIGTERM when the parent dies
    (``PR_SET_PDEATHSIG``): a killed sweep leaves no worker behind. Ctrl-C never reached
    them anyway (ignored above). SIGTERM ends a worker, as Python's default: a forked
    worker would else keep the handler the parent's
    :class:`~snapfit.sweep.interruption.Interruption` put there, and neither that request
    nor its parent's death would end it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    parent = os.getppid()
    with contextlib.suppress(OSError):  # already a session leader: nothing to do
        os.setsid()
    if sys.platform == "linux":
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0)
        if os.getppid() != parent:  # the parent died before the request: go too
            os._exit(1)


def _kill_workers(pool: ProcessPoolExecutor) -> None:
    """End every worker process of ``pool`` at once (SIGKILL: a run cut off writes nothing
    more, and its trace files, in their ``.unstored-*`` folder, are never a run's)."""
    kill = getattr(pool, "kill_workers", None)  # Python 3.14; the processes before it
    if kill is not None:
        kill()
        return
    for process in list((pool._processes or {}).values()):
        with contextlib.suppress(OSError, ValueError):  # gone already, or closed
            process.kill()


class LocalPool:
    """``workers`` processes on this machine (1: in this process, no pool at all), never
    more than there are seeds to run. ``workers``: 1 .. :func:`max_local_workers` (the
    command line refuses more, exit 2)."""

    def __init__(self, workers: int) -> None:
        if not 1 <= workers <= max_local_workers():
            raise ValueError(f"workers = {workers}: 1 .. {max_local_workers()} here")
        self.workers = workers
        self.name = "local processes"

    def results(self, job: Any, seeds: list[int],
                work: Callable[[Any, int], dict[str, Any]] = run_seed
                ) -> Iterator[dict[str, Any]]:
        """Run ``work(job, seed)`` for each of ``seeds`` (a sweep's episodes by default;
        ``assembly-run prepare`` passes its trials); yield the results as they finish.

        Ctrl-C (:class:`~snapfit.sweep.interruption.Interruption`): no new seed starts;
        the runs in progress finish and are yielded; then KeyboardInterrupt. A second
        Ctrl-C: the runs in progress are abandoned at once (their workers killed, or the
        run in this process cut off) and
        :class:`~snapfit.sweep.interruption.RunsAbandoned` raised, naming their seeds."""
        with Interruption() as stop:
            if self.workers <= 1 or len(seeds) <= 1:
                for seed in seeds:
                    stop.check()
                    try:
                        result = work(job, seed)
                    except RunsAbandoned as e:
                        e.seeds = [seed]
                        raise
                    with stop.shielded():
                        yield result
            else:
                yield from self._pooled(job, seeds, work, stop)
            stop.check()

    def _pooled(self, job: Any, seeds: list[int], work: Callable[[Any, int], dict[str, Any]],
                stop: Interruption) -> Iterator[dict[str, Any]]:
        """The seeds on a process pool, handed to it one per free worker (not all at once:
        the pool queues what it is given, and a seed once queued starts even after
        Ctrl-C, as ``cancel_futures`` cancels only what has not reached its queue)."""
        # A forking pool starts all its processes at once: no more than the seeds need.
        size = min(self.workers, len(seeds))
        pool = ProcessPoolExecutor(max_workers=size, initializer=_start_worker)
        todo = iter(seeds)
        running: set[Future[dict[str, Any]]] = set()
        seed_of: dict[Future[dict[str, Any]], int] = {}
        try:
            while True:
                while len(running) < size and not stop.requested:
                    seed = next(todo, None)
                    if seed is None:
                        break
                    future = pool.submit(work, job, seed)
                    seed_of[future] = seed
                    running.add(future)
                if not running:
                    return
                finished, running = wait(running, return_when=FIRST_COMPLETED)
                with stop.shielded():  # every finished run is handed on, a second Ctrl-C or not
                    for fut in finished:
                        yield fut.result()
        except RunsAbandoned as e:
            e.seeds = sorted(seed_of[f] for f in running)
            raise
        except BrokenProcessPool as e:  # from a result, or from a submit after it
            raise SweepPoolError("a worker process died (killed, or out of memory); the "
                                 "runs finished so far are stored") from e
        finally:
            # Nothing is queued. Runs still in progress (abandoned, an error, a consumer
            # that stops) are of no use: nothing would store them, so their workers are
            # killed, not left to run on. Then the pool is waited for here: left to the
            # interpreter's exit, its hook could wake the pool's manager thread as that
            # closed its pipe, and print a traceback after the command's last line.
            if running:
                _kill_workers(pool)
            pool.shutdown(wait=True, cancel_futures=True)

    def __enter__(self) -> LocalPool:
        return self

    def __exit__(self, *exc: object) -> None:
        return None
