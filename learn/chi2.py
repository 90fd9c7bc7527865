"""The snap test's threshold from a wanted detection probability (the closed form).

A window of ``n`` offset-free samples of a true snap is a draw of N(mu, Sigma), so its squared
Mahalanobis distance ``d2 = (x - mu)' Sigma^-1 (x - mu)`` is chi-square with ``n`` degrees of
freedom. The test ``d2 < c^2`` catches a true snap with probability, for even ``n``,

    p = 1 - sum_{i=0}^{n/2-1} (c^2/2)^i / i! * exp(-c^2/2)

(the chi-square CDF with ``n`` degrees of freedom). Offline, ``c`` is solved from a wanted
``p`` (for example 0.99); at run time only the comparison remains.
"""

from __future__ import annotations

import math
import sys


def detection_probability(c: float, n: int) -> float:
    """``p`` for threshold ``c`` (on the distance, not its square) and an even ``n``."""
    if n <= 0 or n % 2:
        raise ValueError(f"the closed form needs an even, positive window length, got {n}")
    half = c * c / 2.0
    term, total = 1.0, 0.0
    for i in range(n // 2):
        if i:
            term *= half / i
        total += term
    return 1.0 - total * math.exp(-half)


def threshold_for(p: float, n: int) -> float:
    """The ``c`` whose test ``d2 < c^2`` catches a true snap with probability ``p``."""
    if not 0.0 < p < 1.0:
        raise ValueError(f"a detection probability is between 0 and 1 (exclusive), got {p}")
    # scipy.optimize costs ~0.4 s to import; only learning solves for c, so it is imported
    # here, not by every command that merely reads a model (check, run).
    from scipy.optimize import brentq

    # p rises monotonically from 0 (c = 0) towards 1; bracket the root, then Brent.
    hi = math.sqrt(n) + 1.0
    while detection_probability(hi, n) < p:
        hi *= 2.0
    return float(brentq(lambda c: detection_probability(c, n) - p, 0.0, hi, xtol=1e-12))


def threshold_agrees(p: float, c: float, n: int, rel_tol: float = 1e-9) -> bool:
    """Whether :func:`threshold_for` of ``p`` is ``c`` within ``rel_tol`` (relative), without
    solving for it (no scipy: a model's reader checks this): ``p`` lies between the
    probabilities of the thresholds ``c (1 -+ rel_tol)``, as the CDF rises monotonically
    (a few units of float rounding of ``p`` either side allowed)."""
    slack = 4 * sys.float_info.epsilon
    return (detection_probability(c * (1.0 - rel_tol), n) - slack <= p
            <= detection_probability(c * (1.0 + rel_tol), n) + slack)
