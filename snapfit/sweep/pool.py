"""Where a sweep's episodes run: this machine's processes, or an existing Dask cluster.

Both yield each run's summary the moment it finishes (in finishing order, not seed order),
so the caller can store it at once: a sweep that is stopped keeps every finished run.
"""

from __future__ import annotations

import signal
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from dsl.errors import SnapfitError
from snapfit.sweep.job import run_seed


class SweepPoolError(SnapfitError):
    """The workers could not be reached or died; the runs finished so far are stored."""


def _ignore_interrupt() -> None:
    """In each worker: Ctrl-C is the parent's to handle (it stores what finished and says
    how to resume); a worker ends with the pool, without a traceback of its own."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class LocalPool:
    """``workers`` processes on this machine (1: in this process, no pool at all)."""

    def __init__(self, workers: int) -> None:
        self.workers = workers
        self.name = "local processes"

    def results(self, job: Any, seeds: list[int],
                work: Callable[[Any, int], dict[str, Any]] = run_seed
                ) -> Iterator[dict[str, Any]]:
        """Run ``work(job, seed)`` for each of ``seeds`` (a sweep's episodes by default;
        ``assembly-run prepare`` passes its trials); yield the results as they finish."""
        if self.workers <= 1:
            for seed in seeds:
                yield work(job, seed)
            return
        pool = ProcessPoolExecutor(max_workers=self.workers, initializer=_ignore_interrupt)
        try:
            futures: list[Future[dict[str, Any]]] = [pool.submit(work, job, s)
                                                     for s in seeds]
            for fut in as_completed(futures):
                try:
                    yield fut.result()
                except BrokenProcessPool as e:
                    raise SweepPoolError("a worker process died (killed, or out of memory); "
                                         "the runs finished so far are stored") from e
        finally:
            # On an interruption, do not wait for the queued seeds: drop them and go.
            pool.shutdown(wait=False, cancel_futures=True)

    def __enter__(self) -> LocalPool:
        return self

    def __exit__(self, *exc: object) -> None:
        return None
