"""The native (generated C) tick computes exactly what the SX tick computes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from dsl.cache import cache_dir
from solver.chain import build_chain
from solver.compile import compile_task
from solver.controller import build_tick
from solver.native import NativeTickWarning, find_compiler, native_tick
from tests.paths import unwritable_folder
from tests.runtime.tasks import probe_task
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


@pytest.mark.skipif(find_compiler() is None, reason="no C compiler on this machine")
def test_unwritable_cache_falls_back_to_the_vm_with_a_warning(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """XDG_CACHE_HOME in a folder that cannot be written: no exception, the VM tick is kept,
    a NativeTickWarning names the folder, and a task still compiles and its tick runs."""
    monkeypatch.delenv("SNAPFIT_CACHE", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(unwritable_folder(tmp_path)))
    ce = build_chain("c", estop_chain())
    tick = build_tick([ce], [(np.zeros(3), np.eye(3))], ce.chi_f, 6, 1e-4)
    with pytest.warns(NativeTickWarning, match="cannot write the tick cache"):
        native, how = native_tick(tick.function)
    assert native is None
    assert "VM" in how and str(cache_dir()) in how
    with pytest.warns(NativeTickWarning):
        compiled = compile_task(probe_task(), {"slot": (np.array([0.5, 0.0, 0.1]), np.eye(3))})
    assert compiled.tick.native is None and "VM" in compiled.tick.backend_note
