"""Fuzz: mutated task texts never escape a front end as anything but a TaskFileError.

1500 mutants of the shipped .task and .yaml files (both kinds mixed) go to each parser.
Every one must load, or raise TaskFileError whose diagnostics all have positions, within
1 s of CPU time (the process's own, so a machine loaded by other work does not make a fast
parser look like a hang: on a 2-core machine with ten other processes running, the peg
tree's mutants took 1.5 s of wall time).
A bigger campaign: ``python -m tests.fuzz.campaign --inputs 20000``.
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from tests.fuzz.mutate import run

ROOT = Path(__file__).resolve().parents[2]
SOURCES = {p.name: p.read_text(encoding="utf-8")
           for p in sorted((ROOT / "tasks").glob("*")) if p.suffix in (".task", ".yaml")}
INPUTS = 1500


def test_the_fuzz_sources_hold_both_syntaxes() -> None:
    """The campaign mutates at least one file of each syntax."""
    assert {Path(n).suffix for n in SOURCES} == {".task", ".yaml"}


def _check(syntax: str, capsys: pytest.CaptureFixture[str]) -> None:
    stats = run(SOURCES, INPUTS, seed=0, clock=time.process_time, syntaxes=(syntax,))
    with capsys.disabled():
        print(f"\nfuzz {stats.summary()}")
    assert [f"{e.reason}\n{e.text[:300]!r}" for e in stats.escapes[:3]] == []
    assert stats.inputs[syntax] == INPUTS
    assert stats.rejected[syntax] > INPUTS // 2


def test_mutants_given_to_the_task_parser_only_raise_positioned_errors(
        capsys: pytest.CaptureFixture[str]) -> None:
    """1500 mutants, seed 0, syntax="task": no other exception, no diagnostic without a
    position, no input slower than 1 s of CPU; most mutants are rejected."""
    _check("task", capsys)


def test_mutants_given_to_the_yaml_parser_only_raise_positioned_errors(
        capsys: pytest.CaptureFixture[str]) -> None:
    """The same for syntax="yaml"."""
    _check("yaml", capsys)
