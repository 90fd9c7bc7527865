"""The native (generated C) tick computes exactly what the SX tick computes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from solver.chain import build_chain
from solver.controller import build_tick
from solver.native import find_compiler, native_tick
from tests.solver.chains import estop_chain


@pytest.mark.skipif(find_compiler() is None, reason="no C compiler on this machine")
def test_native_tick_matches_vm(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Same outputs to 1e-12 on random inputs; a second build is a cache hit."""
    monkeypatch.setenv("SNAPFIT_CACHE", str(tmp_path))
    ce = build_chain("c", estop_chain())
    tick = build_tick([ce], [(np.zeros(3), np.eye(3))], ce.chi_f, 6, 1e-4)
    native, how = native_tick(tick.function)
    assert native is not None, how
    assert "built" in how
    rng = np.random.default_rng(0)
    for _ in range(5):
        args = [rng.normal(size=n) for n in tick.input_sizes]
        for a, b in zip(tick.function(*args), native(*args), strict=True):
            np.testing.assert_allclose(np.array(a), np.array(b), atol=1e-12)
    _, again = native_tick(tick.function)
    assert "from cache" in again
    assert len(list(tmp_path.glob("tick-*.so"))) == 1


def test_without_compiler_the_vm_is_kept(monkeypatch: pytest.MonkeyPatch) -> None:
    """No compiler: no native function, and the reason says the VM runs the tick."""
    monkeypatch.setattr("solver.native.find_compiler", lambda: None)
    ce = build_chain("c", estop_chain())
    tick = build_tick([ce], [(np.zeros(3), np.eye(3))], ce.chi_f, 6, 1e-4)
    native, how = native_tick(tick.function)
    assert native is None and "VM" in how
