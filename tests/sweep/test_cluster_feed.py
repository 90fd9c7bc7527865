"""snapfit.sweep.cluster.DaskCluster.results on a stand-in client (no cluster): how many
seeds are in flight, and what a task the cluster cancelled becomes.

A real cluster once cancelled a seed's task after a worker was killed, and
``distributed.as_completed`` gives a cancelled task's error as its *result*: the sweep then
tried to store a ``FutureCancelledError`` as a summary (an internal error). The seed is
now run again, and a seed cancelled again and again is a :class:`SweepPoolError`.
"""

from __future__ import annotations

from collections import deque
from typing import Any, ClassVar

import distributed
import pytest

from snapfit.sweep import cluster
from snapfit.sweep.cluster import IN_FLIGHT_PER_THREAD, MAX_CANCELS_PER_SEED, DaskCluster
from snapfit.sweep.pool import SweepPoolError


class _Future:
    def __init__(self, seed: int, result: Any, status: str = "finished") -> None:
        self.seed, self.result = seed, result
        self.status = "cancelled" if self.cancelled() else status

    def cancelled(self) -> bool:
        return isinstance(self.result, distributed.client.FutureCancelledError)


class _Client:
    """Runs ``work`` at submit; ``cancel_first[seed]`` times the task of ``seed`` comes back
    cancelled instead."""

    def __init__(self, threads: int, cancel_first: dict[int, int],
                 raises: frozenset[int] = frozenset()) -> None:
        self.threads, self.cancel_first, self.raises = threads, dict(cancel_first), raises
        self.submitted: list[int] = []
        self.cancelled: list[int] = []

    def nthreads(self) -> dict[str, int]:
        return {f"w{i}": 1 for i in range(self.threads)}

    def submit(self, work: Any, job: Any, seed: int, pure: bool) -> _Future:
        self.submitted.append(seed)
        if self.cancel_first.get(seed, 0) > 0:
            self.cancel_first[seed] -= 1
            return _Future(seed, distributed.client.FutureCancelledError(str(seed), "lost"))
        if seed in self.raises:  # as distributed gives a task's error: (type, error, tb)
            error = ValueError(f"seed {seed} raised")
            return _Future(seed, (ValueError, error, None), status="error")
        return _Future(seed, work(job, seed))

    def cancel(self, futures: list[Any]) -> None:
        self.cancelled = [f.seed for f in futures]


class _AsCompleted:
    """``distributed.as_completed(with_results=True)``: futures in the order added."""

    in_flight_seen: ClassVar[list[int]] = []

    def __init__(self, with_results: bool, raise_errors: bool = True) -> None:
        assert with_results and not raise_errors  # the errors are the caller's to handle
        self.queue: deque[_Future] = deque()

    def add(self, future: _Future) -> None:
        self.queue.append(future)
        _AsCompleted.in_flight_seen.append(len(self.queue))

    def count(self) -> int:
        return len(self.queue)

    def is_empty(self) -> bool:
        return not self.queue

    def next_batch(self, block: bool) -> list[tuple[_Future, Any]]:
        """The next finished future (one a call: the feed after each, as a real cluster's
        results come)."""
        f = self.queue.popleft()
        return [(f, f.result)]


def _cluster(monkeypatch: pytest.MonkeyPatch, client: _Client) -> DaskCluster:
    monkeypatch.setattr(cluster, "_client", lambda address: client)
    monkeypatch.setattr(distributed, "as_completed", _AsCompleted)
    _AsCompleted.in_flight_seen = []
    return DaskCluster("tcp://stand-in:1")


def _work(job: Any, seed: int) -> dict[str, Any]:
    return {"seed": seed}


def test_two_seeds_a_thread_are_in_flight_never_more(monkeypatch: pytest.MonkeyPatch) -> None:
    client = _Client(threads=2, cancel_first={})
    rows = list(_cluster(monkeypatch, client).results("job", list(range(9)), _work))
    assert [r["seed"] for r in rows] == list(range(9))
    assert max(_AsCompleted.in_flight_seen) == IN_FLIGHT_PER_THREAD * 2


def test_a_cancelled_seed_is_run_again_not_stored_as_its_error(
        monkeypatch: pytest.MonkeyPatch) -> None:
    client = _Client(threads=1, cancel_first={2: 2})
    rows = list(_cluster(monkeypatch, client).results("job", [0, 1, 2, 3], _work))
    assert sorted(r["seed"] for r in rows) == [0, 1, 2, 3]
    assert all(isinstance(r, dict) for r in rows)
    assert client.submitted.count(2) == 3


def test_a_seed_cancelled_again_and_again_is_a_pool_error(
        monkeypatch: pytest.MonkeyPatch) -> None:
    client = _Client(threads=1, cancel_first={1: MAX_CANCELS_PER_SEED + 1})
    with pytest.raises(SweepPoolError, match=f"cancelled seed 1 {MAX_CANCELS_PER_SEED + 1} "
                                             "times"):
        list(_cluster(monkeypatch, client).results("job", [0, 1, 2], _work))


def test_a_second_ctrl_c_keeps_the_results_in_hand_and_abandons_the_rest(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """A second Ctrl-C while the client waits (RunsAbandoned raised in the wait, as the
    signal handler raises it) with one result received in the same batch as another: both
    received results are yielded (a second Ctrl-C while they are handed on waits for them),
    the exception names the seeds still in flight, and their tasks are cancelled."""
    from snapfit.sweep.interruption import RunsAbandoned

    client = _Client(threads=2, cancel_first={})
    calls = 0

    def next_batch(self: _AsCompleted, block: bool) -> list[tuple[_Future, Any]]:
        nonlocal calls
        calls += 1
        if calls == 2:
            raise RunsAbandoned
        batch = [(f, f.result) for f in (self.queue.popleft(), self.queue.popleft())]
        return batch

    monkeypatch.setattr(_AsCompleted, "next_batch", next_batch)
    got: list[int] = []
    with pytest.raises(RunsAbandoned) as raised:
        for row in _cluster(monkeypatch, client).results("job", list(range(9)), _work):
            got.append(row["seed"])
    assert got == [0, 1]
    # Four seeds were in flight at first (two a thread); the two results fed two more, so
    # seeds 2 to 5 were in flight when the second Ctrl-C came: all abandoned, all cancelled.
    assert raised.value.seeds == [2, 3, 4, 5]
    assert client.cancelled == [0, 1, 2, 3, 4, 5]


def test_a_task_that_raised_is_raised_wherever_it_is_in_a_batch(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """A task whose run raised (an error of the program, not of the cluster) ends the
    sweep with that error, also when it is not the first result of a batch (as_completed
    raises for the first alone), not yielded as a summary nor run again as a cancelled one."""
    client = _Client(threads=2, cancel_first={}, raises=frozenset({1}))

    def next_batch(self: _AsCompleted, block: bool) -> list[tuple[_Future, Any]]:
        return [(f, f.result) for f in (self.queue.popleft(), self.queue.popleft())]

    monkeypatch.setattr(_AsCompleted, "next_batch", next_batch)
    got: list[int] = []
    with pytest.raises(ValueError, match="seed 1 raised"):
        for row in _cluster(monkeypatch, client).results("job", list(range(6)), _work):
            got.append(row["seed"])
    assert got == [0]
    assert client.submitted.count(1) == 1
