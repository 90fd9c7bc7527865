"""Contact states by name (``S0``, ``S12``, ``aborted``): the order they are listed in.

The peg's contact states are numbered; a learned model, its report and its refusals list
them by number, the other names (``aborted``, a dead end) after them.
"""

from __future__ import annotations


def state_key(state: str) -> tuple[int, str]:
    """Order of contact states by number (S2 before S12); other names after them."""
    digits = state[1:]
    return (int(digits), state) if state[:1] == "S" and digits.isdigit() else (10**6, state)


__all__ = ["state_key"]
