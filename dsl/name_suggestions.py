"""The words of an unknown name: a "did you mean", and the names there are.

Every refusal of a name (an unknown state, output, signal, function, parameter, scene or
robot word, a learned model file's key) says what was meant if a known name is close, and
lists the known ones: ``unknown state 'y_serch' (did you mean 'y_search'?); states are a,
b``. The lengths that keep this cheap on hostile input are ``dsl.limits``'.
"""

from __future__ import annotations

import difflib
from collections.abc import Sequence

from dsl.limits import MAX_LISTED_NAMES, MAX_NAME_LENGTH


def closest(name: str, choices: Sequence[str], cutoff: float = 0.6) -> str | None:
    """The choice closest to ``name`` (difflib's ratio at least ``cutoff``), or None.

    Names longer than MAX_NAME_LENGTH are not compared (an error of their own; comparing
    two strings costs the product of their lengths).
    """
    if len(name) > MAX_NAME_LENGTH:
        return None
    short = [c for c in choices if len(c) <= MAX_NAME_LENGTH]
    close = difflib.get_close_matches(name, short, n=1, cutoff=cutoff)
    return close[0] if close else None


def suggestion(name: str, choices: Sequence[str], cutoff: float = 0.6) -> str:
    """``"did you mean 'Fz'?"`` for the :func:`closest` choice (a diagnostic's hint), else
    ``""``."""
    close = closest(name, choices, cutoff)
    return f"did you mean '{close}'?" if close is not None else ""


def did_you_mean(name: str, choices: Sequence[str], cutoff: float = 0.6) -> str:
    """``" (did you mean 'Fz'?)"`` for the :func:`closest` choice, else ``""``."""
    hint = suggestion(name, choices, cutoff)
    return f" ({hint})" if hint else ""


def listing(choices: Sequence[str]) -> str:
    """``"a, b, c"``; past MAX_LISTED_NAMES, the first ones and how many more."""
    if not choices:
        return "(none)"
    if len(choices) <= MAX_LISTED_NAMES:
        return ", ".join(choices)
    return f"{', '.join(choices[:MAX_LISTED_NAMES])} and {len(choices) - MAX_LISTED_NAMES:,} more"


def unknown(kind: str, name: str, choices: Sequence[str], plural: str,
            suggest: bool = True) -> str:
    """``"unknown state 'y_serch' (did you mean 'y_search'?); states are a, b"``.

    ``suggest=False`` leaves out the "did you mean" (a caller with many unknown names).
    """
    guess = did_you_mean(name, choices) if suggest else ""
    return f"unknown {kind} '{name}'{guess}; {plural} are {listing(choices)}"


def unknown_key(key: str, keys: Sequence[str], where: str, of: str) -> str:
    """``"settings.k_sigam: unknown key 'k_sigam' (did you mean 'k_sigma'?); the keys of
    the settings are ..."``: a key of a learned model file that is none of ``keys`` (those
    of ``of``), in the object at the key path ``where`` (``""``: the document itself). The
    approach model and the observation model refuse an unknown key in these words."""
    return f"{where}{'.' if where else ''}{key}: " + unknown("key", key, keys,
                                                             f"the keys of {of}")
