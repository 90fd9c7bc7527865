"""Time parse + check of the shipped .task file: ``python -m tests.dsl_task.bench_load``.

A measurement, not a test: it prints the median and the fastest of ``--repeats`` loads
(the grammar is compiled once, before timing), for the .task file and its YAML twin.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import dsl

ROOT = Path(__file__).resolve().parents[2]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=200)
    args = ap.parse_args()
    for path in (ROOT / "tasks" / "estop_button.task", ROOT / "tasks" / "estop_button.yaml"):
        text, syntax = path.read_text(encoding="utf-8"), dsl.load.syntax_of(path)
        dsl.load_text(text, path.name, syntax)
        took = []
        for _ in range(args.repeats):
            start = time.perf_counter()
            dsl.load_text(text, path.name, syntax)
            took.append(time.perf_counter() - start)
        print(f"{path.name}: load + check median {statistics.median(took) * 1e3:.2f} ms, "
              f"fastest {min(took) * 1e3:.2f} ms over {args.repeats}")


if __name__ == "__main__":
    main()
