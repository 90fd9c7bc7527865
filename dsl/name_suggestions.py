"""The words of an unknown name: a "did you mean", and the names there are.

Every refusal of a name (an unknown state, output, signal, function, parameter, scene or
robot word, a learned model file's key) says what was meant if a known name is close, and
lists the known ones: ``unknown state 'y_serch' (did you mean 'y_search'?); states are a,
b``. The lengths that keep this cheap on hostile input are ``dsl.limits``'; so is the cap
on the errors of one list of names (:func:`unknown_in_list`).
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping, Sequence
from typing import Any

from dsl.errors import Diagnostic
from dsl.limits import MAX_LISTED_NAMES, MAX_NAME_LENGTH, MAX_UNKNOWN_IN_LIST


def closest(name: str, choices: Sequence[str], cutoff: float = 0.6) -> str | None:
    """The choice closest to ``name`` (difflib's ratio at least ``cutoff``), or None.

    Names longer than MAX_NAME_LENGTH are not compared (an error of their own; comparing
    two strings costs the product of their lengths).
    """
    if len(name) > MAX_NAME_LENGTH:
        return None
    short = [c for c in choices if len(c) <= MAX_NAME_LENGTH]
    close = difflib.get_close_matches(name, short, n=1, cutoff=cutoff)
    if close:
        return close[0]
    # The name in other case ('Z_U', 'fz'): compared without case, the choice as written.
    folded: dict[str, str] = {}
    for c in short:
        folded.setdefault(c.lower(), c)
    close = difflib.get_close_matches(name.lower(), list(folded), n=1, cutoff=cutoff)
    return folded[close[0]] if close else None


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


def unknown_in_list(names: Sequence[tuple[str, str]], choices: Sequence[str], kind: str,
                    plural: str, the_list: str, hint: str = "") -> list[Diagnostic]:
    """The errors of the unknown names of one list (the outputs a state or an element
    constrains, as a ``hold`` line lists them, or names free; the states an estimator runs
    in). ``names``: each unknown name
    with its key path, in the list's order; ``choices``: the known names (``plural``, as
    ``outputs``); ``the_list``: the list in words (``the free list of state 's'``).

    Each of the first MAX_UNKNOWN_IN_LIST names is :func:`unknown`'s error at its key path;
    one more, at the next name, counts the rest (``4,990 more names in the free list of
    state 's' are no output: 'a10', ...; outputs are x, y``), with ``hint``: a list of
    5,000 names that are no output is a mistake of another kind than a misspelt one, and
    was 5,000 errors."""
    found = [Diagnostic(unknown(kind, name, choices, plural), None, key_path=at)
             for name, at in names[:MAX_UNKNOWN_IN_LIST]]
    rest = names[MAX_UNKNOWN_IN_LIST:]
    if rest:
        found.append(Diagnostic(
            f"{len(rest):,} more names in {the_list} are no {kind}: "
            f"{listing([repr(name) for name, _ in rest])}; {plural} are {listing(choices)}",
            None, key_path=rest[0][1], hint=hint))
    return found


def unknown_key(key: str, keys: Sequence[str], where: str, of: str) -> str:
    """``"settings.k_sigam: unknown key 'k_sigam' (did you mean 'k_sigma'?); the keys of
    the settings are ..."``: a key of a learned model file that is none of ``keys`` (those
    of ``of``), in the object at the key path ``where`` (``""``: the document itself). The
    approach model and the observation model refuse an unknown key in these words."""
    return f"{where}{'.' if where else ''}{key}: " + unknown("key", key, keys,
                                                             f"the keys of {of}")


def first_unknown_key(data: Mapping[Any, Any], keys: Sequence[str], where: str,
                      of: str) -> str | None:
    """:func:`unknown_key`'s refusal of the first key of ``data`` (the object at the key
    path ``where``) that is none of ``keys``, else None."""
    extra = next((k for k in data if k not in keys), None)
    return None if extra is None else unknown_key(str(extra), keys, where, of)
