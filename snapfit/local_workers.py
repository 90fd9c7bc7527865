"""How many local worker processes a sweep or ``prepare`` may start on this machine.

A local pool forks all its processes at once. The episodes are CPU-bound, so more than one
worker a CPU only shares the cores, and each worker holds ~100 MB: a slip such as
``--workers 1000`` (a thousand forks, the machine out of memory, other work killed) must
be refused before anything starts, not found by the kernel's out-of-memory killer.
"""

from __future__ import annotations

import os

WORKERS_PER_CPU = 4
"""The most local workers per usable CPU."""


def usable_cpus() -> int:
    """CPUs this process may run on (its affinity where the platform tells it)."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


def max_local_workers() -> int:
    """The largest ``--workers`` a local pool takes on this machine."""
    return WORKERS_PER_CPU * usable_cpus()


__all__ = ["WORKERS_PER_CPU", "max_local_workers", "usable_cpus"]
