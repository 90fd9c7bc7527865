"""The tick as native code: CasADi generates C, the system compiler builds a shared library.

The SX virtual machine evaluates the fused e-stop tick in ~14 us; compiled, the C function
takes ~0.95 us and a call through its preallocated buffer (``Function.buffer``) ~1.4 us
(docs/architecture.md, "Measuring the tick").
Building takes ~0.7 s, so libraries are cached by the hash of their C source and flags: a
task compiles once per machine, not once per run.

``-O2`` and nothing more. Measured on the e-stop tick (a C harness, best of 3000 blocks of
2000 calls): ``-O3`` 2 % faster; ``-march=native`` ~10 % (0.09 us of a ~9 us control tick)
but it lets gcc fuse multiplies and adds (FMA) where the CPU has them, so the outputs
changed in the last bits and the same task would round differently from machine to machine.

Where no C compiler is found, where it fails, or where the cache folder cannot be written,
:func:`native_tick` returns ``None`` and the caller keeps the SX function (and says so; an
unwritable cache also warns, :class:`NativeTickWarning`, since it is the machine's set-up
the user may want to fix): correctness never depends on the compiler, only speed.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
import warnings
from pathlib import Path

import casadi as ca

from dsl.cache import cache_dir

CC_FLAGS = ("-O2", "-fPIC", "-shared")


class NativeTickWarning(UserWarning):
    """The native tick could not be built or cached: the tick runs, slower, in the VM."""


def find_compiler() -> str | None:
    """The C compiler to use: ``$CC`` if set, else ``cc`` or ``gcc`` on the PATH."""
    for name in (os.environ.get("CC"), "cc", "gcc"):
        if name and shutil.which(name):
            return name
    return None


def native_tick(fn: ca.Function) -> tuple[ca.Function | None, str]:
    """A compiled copy of ``fn`` and a one-line account of how it was obtained.

    Returns ``(None, reason)`` when it cannot be built; the caller falls back to ``fn``.
    """
    compiler = find_compiler()
    if compiler is None:
        return None, "no C compiler (cc/gcc) found: the tick runs in CasADi's VM"
    with tempfile.TemporaryDirectory() as tmp:
        gen = ca.CodeGenerator("tick.c", {"with_header": False})
        gen.add(fn)
        gen.generate(tmp + os.sep)
        source = Path(tmp, "tick.c").read_bytes()
    digest = hashlib.sha256(source + " ".join(CC_FLAGS).encode()).hexdigest()[:20]
    folder = cache_dir()
    lib = folder / f"tick-{digest}.so"
    how = f"native tick from cache {lib}"
    if not lib.exists():
        try:
            failure = _build(compiler, source, folder, lib)
        except OSError as e:
            note = (f"cannot write the tick cache {folder} ({e.strerror or e}): the tick runs "
                    "in CasADi's VM; set SNAPFIT_CACHE to a writable folder")
            warnings.warn(note, NativeTickWarning, stacklevel=2)
            return None, note
        if failure is not None:
            return None, failure
        how = f"native tick built with {compiler} into {lib}"
    return ca.external(fn.name(), str(lib)), how


def _build(compiler: str, source: bytes, folder: Path, lib: Path) -> str | None:
    """Compile ``source`` into ``lib`` inside ``folder``; the compiler's complaint, or None.

    Raises OSError when ``folder`` cannot be created or written.
    """
    folder.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=folder) as tmp:
        src = Path(tmp, "tick.c")
        src.write_bytes(source)
        out = Path(tmp, "tick.so")
        proc = subprocess.run([compiler, *CC_FLAGS, str(src), "-o", str(out)],
                              capture_output=True, text=True, check=False)
        if proc.returncode != 0:
            return f"{compiler} failed ({proc.stderr.strip()[:200]}): VM tick"
        os.replace(out, lib)  # atomic: parallel runs never load a half-written file
    return None
