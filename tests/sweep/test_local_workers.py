"""How many local processes a pool may start: a slip in ``--workers`` must not fork the
machine out of memory (seen: ``--workers 1000`` forked a thousand processes at once and the
kernel's out-of-memory killer took other work with them)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest

import snapfit.sweep.pool as pool_module
from snapfit.cli import main
from snapfit.local_workers import WORKERS_PER_CPU, max_local_workers, usable_cpus
from snapfit.sweep.pool import LocalPool
from tests.sweep.helpers import ROOT

ESTOP = str(ROOT / "tasks" / "estop_button.task")


def test_the_bound_is_four_workers_a_usable_cpu() -> None:
    assert usable_cpus() >= 1
    assert max_local_workers() == WORKERS_PER_CPU * usable_cpus()
    if hasattr(os, "sched_getaffinity"):
        assert usable_cpus() == len(os.sched_getaffinity(0))


@pytest.mark.parametrize("command", ["sweep", "prepare"])
def test_more_workers_than_the_bound_is_refused_before_anything_runs(
        command: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Exit 2 with the bound and the way to more (a Dask cluster); no folder written."""
    too_many = str(max_local_workers() + 1)
    args = ([command, ESTOP, "--seeds", "2"] if command == "sweep"
            else [command, str(ROOT / "tasks" / "peg_in_hole.task"), "--per-pair", "1"])
    with pytest.raises(SystemExit) as e:
        main([*args, "--workers", too_many, "--out", str(tmp_path / "out")])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert f"'{too_many}' is more local workers than this machine takes" in err
    assert f"at most {max_local_workers()}" in err and "Dask cluster" in err
    assert not (tmp_path / "out").exists()


def test_the_bound_itself_is_taken() -> None:
    assert LocalPool(max_local_workers()).workers == max_local_workers()
    with pytest.raises(ValueError, match=r"1 \.\. "):
        LocalPool(max_local_workers() + 1)


def _square(job: Any, seed: int) -> dict[str, Any]:
    return {"seed": seed, "value": job * seed * seed}


def test_a_pool_starts_no_more_processes_than_there_are_seeds(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """A forking ProcessPoolExecutor starts max_workers processes at once: it is sized
    by the seeds to run when they are fewer than the workers asked for."""
    sizes: list[int] = []
    real = pool_module.ProcessPoolExecutor

    def sized(max_workers: int, **kwargs: Any) -> Any:
        sizes.append(max_workers)
        return real(max_workers=max_workers, **kwargs)

    monkeypatch.setattr(pool_module, "ProcessPoolExecutor", sized)
    pool = LocalPool(max_local_workers())
    got = sorted(r["value"] for r in pool.results(3, [1, 2], work=_square))
    assert got == [3, 12] and sizes == [2]
    # One seed runs in this process: no pool at all.
    assert [r["value"] for r in pool.results(3, [5], work=_square)] == [75] and sizes == [2]
