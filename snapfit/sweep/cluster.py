"""Run a sweep's episodes on an existing Dask distributed cluster (``--scheduler``).

The cluster is started by the user (``dask scheduler``, ``dask worker ADDRESS`` on each
machine, from an environment where snapfit is installed with the ``cluster`` extra). Each
seed is one Dask task calling :func:`snapfit.sweep.job.run_seed`, the very function the local
pool calls, so a seed gives the same summary on either. Dask re-runs the task of a worker
that dies on another worker; the client stores each summary as it arrives.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from typing import Any

from snapfit.errors import UsageError
from snapfit.sweep.interruption import Interruption, RunsAbandoned
from snapfit.sweep.job import run_seed
from snapfit.sweep.pool import SweepPoolError


class SchedulerError(UsageError):
    """``--scheduler``: no Dask there, no scheduler at the address, or it has no workers."""


CONNECT_TIMEOUT_S = 10.0


IN_FLIGHT_PER_THREAD = 2
"""Seeds submitted and not yet finished, per worker thread: one running and one waiting at
the worker, so that a thread never idles between runs for the round trip that hands it the
next (one a thread: 2 workers ran 1.53-1.89x the episodes of 1, median 1.62x, against
1.82x with every seed submitted at once). After Ctrl-C a thread runs at most the one
waiting, which is stored."""


MAX_CANCELS_PER_SEED = 3
"""Times a seed whose task the cluster cancelled (a lost worker, data lost with it) is run
again before the sweep gives up on the cluster."""

def _client(address: str) -> Any:
    try:
        from distributed import Client
    except ImportError as e:
        raise SchedulerError("--scheduler needs Dask: pip install 'snapfit[cluster]'") from e
    try:
        return Client(address, timeout=CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError, ValueError) as e:
        raise SchedulerError(f"--scheduler {address}: cannot reach a Dask scheduler there "
                             f"({type(e).__name__}: {e})") from e


class DaskCluster:
    """A connection to the scheduler at ``address`` (use as a context manager)."""

    def __init__(self, address: str) -> None:
        self.address = address
        self.name = f"Dask cluster {address}"
        self._client = _client(address)
        if not self._client.nthreads():
            self._client.close()
            raise SchedulerError(f"--scheduler {address}: the scheduler has no workers")

    @property
    def workers(self) -> int:
        """Worker threads of the cluster (each runs one episode at a time)."""
        return int(sum(self._client.nthreads().values()))

    def results(self, job: Any, seeds: list[int],
                work: Callable[[Any, int], dict[str, Any]] = run_seed
                ) -> Iterator[dict[str, Any]]:
        """Run ``work(job, seed)`` for ``seeds`` on the cluster (a sweep's episodes by
        default); yield the results as they finish.

        Seeds are submitted ``IN_FLIGHT_PER_THREAD`` per worker thread the cluster has,
        not all at once: a task the scheduler has handed to a worker may start after
        Ctrl-C, and it runs to its end (a run wasted; its ``--traces`` files left in their
        ``.unstored-*`` folder, which a resume removes) if it is cancelled. On
        Ctrl-C (:class:`~snapfit.sweep.interruption.Interruption`) no new seed is
        submitted; every seed submitted (the runs in progress and the ones waiting at a
        worker, which start anyway) finishes and is yielded, then KeyboardInterrupt. A
        second Ctrl-C abandons them at once: every result already received is yielded, the
        others are cancelled (a task running on a worker cannot be stopped: it runs to its
        end, and its result is dropped), then
        :class:`~snapfit.sweep.interruption.RunsAbandoned`, naming their seeds."""
        from distributed import as_completed

        todo = iter(seeds)
        # Errors handled below, the same for every result of a batch: as_completed raises
        # only for the first of one (next_batch takes the others off its queue as they are).
        running = as_completed(with_results=True, raise_errors=False)
        seed_of: dict[Any, int] = {}
        cancels: dict[int, int] = {}
        with Interruption() as stop:

            def submit(seed: int) -> None:
                # The job with each seed, not scattered once: a task of a seed submitted
                # after a worker was lost depended on the scattered copy, which the
                # scheduler could count among the lost data and cancel the task with it.
                future = self._client.submit(work, job, seed, pure=False)
                seed_of[future] = seed
                running.add(future)

            def feed() -> None:
                # The cluster's threads asked once a call (a round trip to the scheduler),
                # not once a seed submitted: a lost worker still lowers the next call's.
                limit = max(1, IN_FLIGHT_PER_THREAD * self.workers)
                while not stop.requested and running.count() < limit:
                    seed = next(todo, None)
                    if seed is None:
                        return
                    submit(seed)

            stored: set[Any] = set()
            try:
                feed()
                while not running.is_empty():
                    batch = running.next_batch(block=True)  # a second Ctrl-C raises here
                    with stop.shielded():  # and waits while results are in hand
                        for future, result in batch:
                            seed = seed_of[future]
                            if future.status == "error":  # the task raised: as before
                                _, error, traceback = result
                                raise error.with_traceback(traceback)
                            if isinstance(result, BaseException):
                                # as_completed gives a cancelled task's CancelledError as
                                # its result: run the seed again.
                                cancels[seed] = cancels.get(seed, 0) + 1
                                if cancels[seed] > MAX_CANCELS_PER_SEED:
                                    raise SweepPoolError(
                                        f"the cluster cancelled seed {seed} "
                                        f"{cancels[seed]} times ({result!r})")
                                submit(seed)
                                continue
                            stored.add(future)
                            yield result
                        feed()
            except RunsAbandoned as e:
                e.seeds = sorted({seed_of[f] for f in seed_of if f not in stored
                                  and not f.cancelled()})
                raise
            finally:
                self._client.cancel(list(seed_of))
            stop.check()

    def __enter__(self) -> DaskCluster:
        return self

    def __exit__(self, *exc: object) -> None:
        self._client.close()
