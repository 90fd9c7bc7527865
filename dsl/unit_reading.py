"""How a unit text was read, for the message when it has the wrong dimension.

Units read left to right with equal precedence (``dsl.units``): ``deg/s/N m`` is
``(deg/s/N) m``, not the torque gain ``deg/s/(N m)`` that was meant. When putting the
product after the last ``/`` in parentheses gives the wanted dimension, the message says
how the text was read and what to write instead.
"""

from __future__ import annotations

import re

from dsl.units import Dims, UnitError, parse_unit

# The last '/' and the product after it: two or more factors, no parentheses.
_TAIL = re.compile(r"^(?P<head>.*/)\s*(?P<first>[^\s*/()]+)(?P<rest>(?:\s*\*?\s*[^\s*/()]+)+)\s*$")


def regrouped(unit_text: str, wanted: Dims) -> tuple[str, str] | None:
    """How ``unit_text`` reads and what was meant: ``("(deg/s/N) m", "deg/s/(N m)")`` when
    the parenthesised product after the last '/' has the ``wanted`` dimension, else None."""
    found = _TAIL.match(unit_text)
    if found is None:
        return None
    head, first, rest = found["head"], found["first"], found["rest"].strip()
    meant = f"{head}({first} {rest.lstrip('* ')})"
    try:
        if parse_unit(meant)[1] != wanted:
            return None
    except UnitError:
        return None
    return f"({head}{first}) {rest}", meant
