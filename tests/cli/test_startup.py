"""Start-up stays light: the CLI's commands load without the learning and statistics
libraries.

scikit-learn takes ~1.5-2 s to import, more than ``check``'s whole 1 s budget; only the
learners fit with it, so they import it when they fit. It crept back into start-up twice
(a module-level import in a learner the CLI's parser reaches), hence this test. So did
``scipy.stats`` (~0.7 s, for a sweep report's Wilson interval alone: a module-level import
in the sweep's figures, which ``compare``'s parser reached): 2.5 s for a ``check`` that
refused a YAML indentation, 1.6 s without it.
"""

from __future__ import annotations

import subprocess
import sys


def test_the_cli_and_its_parser_do_not_import_scikit_learn() -> None:
    code = ("import sys, snapfit.cli; snapfit.cli.build_parser(); "
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'sklearn')[:3])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "[]", f"imported at start-up: {out}"


def test_the_cli_and_its_parser_do_not_import_scipy_stats() -> None:
    code = ("import sys, snapfit.cli; snapfit.cli.build_parser(); "
            "print('scipy.stats' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "False", "scipy.stats imported at start-up"
