"""The size and depth limits of a task file, in one place.

A task file is data that may come from anywhere (an editor, a generator, an attacker), so
every dimension along which it can grow has a stated limit. Each limit is checked where it
is cheap and *before* the code that could exhaust the stack or the clock meets the input
(the YAML composer and the expression tree are recursive; listing 20,000 state names in
each of 20,000 messages is quadratic). Exceeding one is an ordinary positioned error that
names the limit, as :func:`exceeded` words it. ``docs/language.md`` ("Limits") lists them
for task-file authors.

The values are far above any real task (the shipped e-stop task has 12 states, conditions
4 levels deep, YAML 6 levels deep, names of at most 13 characters).
"""

from __future__ import annotations

# The largest task file read, in bytes (UTF-8): 20,000 states in the YAML syntax are 5.7 MB.
MAX_FILE_BYTES = 8 * 1024 * 1024

# The deepest expression or condition: each 'not', unary '-', parenthesis, function call
# and each further operand of a chain of '+', '-', '*', '/' is one level (the tree that
# the checks, the solver and the runtime walk recursively).
MAX_EXPRESSION_DEPTH = 32

# The deepest nesting of YAML mappings and lists ("states.s.constraints.z.position" is 5).
MAX_YAML_DEPTH = 32

# The most states (not counting the final states) one task may have.
MAX_STATES = 20_000

# The longest name (of a state, output, coordinate, frame, chain, joint, ...), in characters.
MAX_NAME_LENGTH = 64

# The longest run of digits in a task file: Python refuses to read an integer of more
# than 4,300 digits, and no quantity needs 100 (1e308 is the largest float).
MAX_DIGITS = 100

# Messages about an unknown name list at most this many of the known names ...
MAX_LISTED_NAMES = 20
# ... and a "did you mean" is offered for at most this many unknown names of one file:
# finding the closest of n names costs O(n), so suggesting for every one of n is O(n^2).
MAX_SUGGESTIONS = 50
# A list of names (a state's or an element's constraints, as a ``hold`` line lists them,
# its ``free``, an estimator's states) gets an error of its own at each of its first this
# many unknown names; one more error, at the next, counts the rest (5,000 unknown names on
# one line were 5,000 errors of three lines each): dsl.name_suggestions.unknown_in_list.
MAX_UNKNOWN_IN_LIST = 10


def exceeded(what: str, value: int, limit: int, unit: str = "") -> str:
    """The message for a limit: ``"the file has 20,001 states; the limit is 20,000"``."""
    sep = " " if unit else ""
    return f"{what} {value:,}{sep}{unit}; the limit is {limit:,}{sep}{unit}"


__all__ = ["MAX_DIGITS", "MAX_EXPRESSION_DEPTH", "MAX_FILE_BYTES", "MAX_LISTED_NAMES",
           "MAX_NAME_LENGTH", "MAX_STATES", "MAX_SUGGESTIONS", "MAX_UNKNOWN_IN_LIST",
           "MAX_YAML_DEPTH", "exceeded"]
