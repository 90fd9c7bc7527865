"""A bigger fuzz campaign than CI runs: ``python -m tests.fuzz.campaign --inputs 20000``.

Prints the counts, the slowest input, and every escape (with its text) if there are any;
the exit status is the number of escapes (0 when the contract holds).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tests.fuzz.mutate import run

ROOT = Path(__file__).resolve().parents[2]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--inputs", type=int, default=20000, help="mutated inputs per syntax")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    sources = {p.name: p.read_text(encoding="utf-8")
               for p in sorted((ROOT / "tasks").glob("*")) if p.suffix in (".task", ".yaml")}
    stats = run(sources, args.inputs, args.seed)
    print(stats.summary())
    for e in stats.escapes[:20]:
        print(f"--- {e.syntax}: {e.reason}\n{e.text!r}")
    return min(len(stats.escapes), 100)


if __name__ == "__main__":
    sys.exit(main())
