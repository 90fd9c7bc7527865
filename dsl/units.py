"""Units of task files: dimensions, quantity strings, readable formatting.

Inside snapfit every number is SI. Task files write quantities with units (``"-3 mm"``,
``"0.5 mm/s/N"``, ``"20 deg/s/(N m)"``); this module turns such text into an SI value and
a dimension, and back into readable text.

A dimension is a tuple of exponents of (length m, mass kg, time s, angle rad). Angles are
kept as a dimension of their own, so that a setpoint in ``deg`` cannot be given to a
length output by mistake.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from dsl.errors import SnapfitError
from dsl.name_suggestions import closest

Dims = tuple[int, int, int, int]

DIMENSIONLESS: Dims = (0, 0, 0, 0)
LENGTH: Dims = (1, 0, 0, 0)
MASS: Dims = (0, 1, 0, 0)
TIME: Dims = (0, 0, 1, 0)
ANGLE: Dims = (0, 0, 0, 1)
FORCE: Dims = (1, 1, -2, 0)
TORQUE: Dims = (2, 1, -2, 0)
VELOCITY: Dims = (1, 0, -1, 0)
ANGULAR_VELOCITY: Dims = (0, 0, -1, 1)
RATE: Dims = (0, 0, -1, 0)
STIFFNESS: Dims = (0, 1, -2, 0)
ANGULAR_STIFFNESS: Dims = (2, 1, -2, -1)
FORCE_GAIN: Dims = (0, -1, 1, 0)
TORQUE_GAIN: Dims = (-2, -1, 1, 1)
FORCE_RATE: Dims = (1, 1, -3, 0)
TORQUE_RATE: Dims = (2, 1, -3, 0)


def mul(a: Dims, b: Dims) -> Dims:
    """Dimension of a product."""
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3])


def div(a: Dims, b: Dims) -> Dims:
    """Dimension of a quotient."""
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3])


def power(a: Dims, n: int) -> Dims:
    """Dimension of ``a`` raised to the integer power ``n``."""
    return (a[0] * n, a[1] * n, a[2] * n, a[3] * n)


# Unit symbols: scale to SI and dimension. Prefixed forms are listed, not derived, so the
# set is closed and the "did you mean" list stays short.
UNITS: dict[str, tuple[float, Dims]] = {
    "m": (1.0, LENGTH),
    "cm": (1e-2, LENGTH),
    "mm": (1e-3, LENGTH),
    "um": (1e-6, LENGTH),
    "kg": (1.0, MASS),
    "g": (1e-3, MASS),
    "s": (1.0, TIME),
    "ms": (1e-3, TIME),
    "rad": (1.0, ANGLE),
    "deg": (math.pi / 180.0, ANGLE),
    "N": (1.0, FORCE),
    "mN": (1e-3, FORCE),
    "kN": (1e3, FORCE),
    "Nm": (1.0, TORQUE),
    "Nmm": (1e-3, TORQUE),
    "Hz": (1.0, RATE),
}

# Readable unit per dimension for format_quantity and messages: (unit text, noun).
_DISPLAY: dict[Dims, tuple[str, str]] = {
    DIMENSIONLESS: ("", "a plain number"),
    LENGTH: ("mm", "a length"),
    ANGLE: ("deg", "an angle"),
    MASS: ("kg", "a mass"),
    TIME: ("s", "a time"),
    FORCE: ("N", "a force"),
    TORQUE: ("N m", "a torque"),
    VELOCITY: ("mm/s", "a velocity"),
    ANGULAR_VELOCITY: ("deg/s", "an angular velocity"),
    RATE: ("/s", "a rate"),
    STIFFNESS: ("N/m", "a stiffness"),
    ANGULAR_STIFFNESS: ("N m/deg", "a rotational stiffness"),
    FORCE_GAIN: ("mm/s/N", "a force gain"),
    TORQUE_GAIN: ("deg/s/(N m)", "a torque gain"),
    FORCE_RATE: ("N/s", "a force rate"),
    TORQUE_RATE: ("N m/s", "a torque rate"),
}


class UnitError(SnapfitError):
    """A quantity or unit text could not be read. ``offset``: 0-based index of the fault."""

    def __init__(self, message: str, offset: int = 0, hint: str = "") -> None:
        self.message = message
        self.offset = offset
        self.hint = hint
        super().__init__(message)


@dataclass(frozen=True)
class Quantity:
    """A quantity as read: SI value, dimension, the unit as written and the written number."""

    value_si: float
    dims: Dims
    unit_text: str
    written: float


_TOKEN = re.compile(r"\s*(?:(?P<word>[A-Za-z]+)|(?P<one>1)|(?P<pow>\^\s*-?\d+)|(?P<op>[*/()]))")
_NUMBER = re.compile(r"\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)")


class _UnitParser:
    """Recursive descent over unit text: products (space or ``*``), quotients, parentheses.

    Operators are left-associative with equal precedence, the way units are read aloud:
    ``mm/s/N`` is ``(mm/s)/N`` and ``N m/rad`` is ``(N m)/rad``.
    """

    def __init__(self, text: str, base: int) -> None:
        self.text = text
        self.base = base
        self.tokens: list[tuple[str, str, int]] = []
        i = 0
        while i < len(text):
            if text[i:].strip() == "":
                break
            m = _TOKEN.match(text, i)
            if m is None:
                j = i + len(text[i:]) - len(text[i:].lstrip())
                sign = non_ascii_sign(text, j, in_unit=True)
                if sign is not None:
                    raise UnitError(sign.message, base + sign.offset, sign.hint)
                raise UnitError(f"unexpected {text[j]!r} in unit {text.strip()!r}", base + j)
            kind = m.lastgroup or ""
            start = m.start(kind)
            self.tokens.append((kind, m.group(kind), start))
            i = m.end()
        self.i = 0

    def _peek(self) -> tuple[str, str, int] | None:
        return self.tokens[self.i] if self.i < len(self.tokens) else None

    def parse(self) -> tuple[float, Dims]:
        tok = self._peek()
        if tok is not None and tok[1] == "/":
            # A leading slash reads as "1/": "8 /s".
            scale, dims = 1.0, DIMENSIONLESS
        else:
            scale, dims = self._factor()
        while (tok := self._peek()) is not None and tok[1] != ")":
            if tok[1] == "/":
                self.i += 1
                s2, d2 = self._factor()
                scale, dims = scale / s2, div(dims, d2)
            else:
                if tok[1] == "*":
                    self.i += 1
                s2, d2 = self._factor()
                scale, dims = scale * s2, mul(dims, d2)
        return scale, dims

    def _factor(self) -> tuple[float, Dims]:
        tok = self._peek()
        if tok is None:
            raise UnitError(f"unit {self.text.strip()!r} ends early", self.base + len(self.text))
        kind, value, at = tok
        self.i += 1
        if kind == "word":
            if value not in UNITS:
                raise unknown_unit(value, self.base + at)
            scale, dims = UNITS[value]
        elif kind == "one":
            scale, dims = 1.0, DIMENSIONLESS
        elif value == "(":
            scale, dims = self.parse()
            close = self._peek()
            if close is None or close[1] != ")":
                raise UnitError(f"unbalanced '(' in unit {self.text.strip()!r}", self.base + at)
            self.i += 1
        else:
            raise UnitError(f"unexpected {value!r} in unit {self.text.strip()!r}", self.base + at)
        nxt = self._peek()
        if nxt is not None and nxt[0] == "pow":
            self.i += 1
            n = int(nxt[1].lstrip("^").strip())
            scale, dims = scale**n, power(dims, n)
        return scale, dims


# Time units a task file does not take, with what it does ("mm/min" read as "did you mean
# 'm'?", a length): the control loop's clock is in seconds.
_OTHER_TIME = {"min": "1 min is 60 s", "minute": "1 min is 60 s", "h": "1 h is 3600 s",
               "hr": "1 h is 3600 s", "hour": "1 h is 3600 s", "sec": "write 's'",
               "secs": "write 's'", "msec": "write 'ms'", "us": "1 us is 0.001 ms"}


COMPOUND_UNITS = tuple(dict.fromkeys([
    *(u for u, _ in _DISPLAY.values() if u[:1].isalpha() and any(c in u for c in " /^")),
    "m/s", "rad/s", "mm/s^2", "m/s^2", "deg/s^2", "N/mm", "N mm", "N m/rad", "kg m^2"]))
"""Units of more than one symbol that task files write often (the units messages show each
dimension in, :data:`_DISPLAY`, and more): a word that is one of them
with its '/', '^' and blanks left out, in its own case (``mms``, ``degs``), is taken for it
after a slip of the shift key (``MM``) and before the closest symbol."""


def _squeezed(unit: str) -> str:
    return "".join(ch for ch in unit if ch not in "/^ *()")


def unknown_unit(word: str, offset: int = 0) -> UnitError:
    """The error for a unit symbol that is not in :data:`UNITS`, with a suggestion."""
    # A slip of the shift key ("MM", "nm") is the likeliest mistake: try that first; then a
    # compound unit whose separators were left out ("mms" for "mm/s", not "ms").
    close = next((u for u in UNITS if u.lower() == word.lower()), None)
    close = close or next((u for u in COMPOUND_UNITS if _squeezed(u) == word), None)
    close = close or closest(word, list(UNITS), cutoff=0.5)
    guess = f" (did you mean '{close}'?)" if close else ""
    if word in _OTHER_TIME:
        guess = f" (times are in s or ms: {_OTHER_TIME[word]})"
    return UnitError(
        f"unknown unit '{word}'{guess}; units are {', '.join(UNITS)}, and their products "
        "and quotients (N m, mm/s, mm/s^2)", offset
    )


# Signs of units that task files write in ASCII letters: U+00B5 MICRO SIGN and U+03BC
# GREEK SMALL LETTER MU (keyboards give either), U+00B0 DEGREE SIGN and U+00BA (the
# ordinal indicator typed for it), U+00B7 MIDDLE DOT, U+22C5 DOT OPERATOR, U+2219 BULLET
# OPERATOR and U+00D7 MULTIPLICATION SIGN (a product); the superscript digits and minus of
# a power (m/s², s⁻¹), which units write with '^'; and U+2212 MINUS SIGN, which a word
# processor or a data sheet puts for '-' (−5 mm, s^−1).
_MICRO, _DEGREE, _DOT = "\u00b5\u03bc", "\u00b0\u00ba", "\u00b7\u22c5\u2219\u00d7"
_MINUS = "\u2212"
_SUPERSCRIPTS = {"\u2070": "0", "\u00b9": "1", "\u00b2": "2", "\u00b3": "3", "\u2074": "4",
                 "\u2075": "5", "\u2076": "6", "\u2077": "7", "\u2078": "8", "\u2079": "9",
                 "\u207b": "-"}
_POWER = re.compile("[" + "".join(_SUPERSCRIPTS) + "]+")
_LETTERS = re.compile(r"[A-Za-z]*")
_WORD_BEFORE = re.compile(r"[A-Za-z]+\Z")


def non_ascii_sign(text: str, at: int, in_unit: bool = False) -> UnitError | None:
    """The error for a unit written with a sign that is not ASCII at ``text[at]`` (``5 µm``,
    ``90°``, ``1 N·m``, ``9.81 m/s²``, ``−5 mm``), naming the ASCII spelling; None when
    ``text[at]`` is no such sign, or stands where no unit is (after no number, unit, ``/``,
    ``*`` or ``(``; a power after no unit or ``)``; ``in_unit``: ``text`` is a unit's text,
    where every place is). The error's offset is the sign's: ``at``, or for a ``^`` at
    ``text[at]`` the sign of the power after it (``s^−1``, ``m^²``), where the caller's
    reader stopped. Blanks may stand on either side of a product's sign (``N × m``)."""
    sign = text[at:at + 1]
    before = text[:at].rstrip(" \t")
    word = _WORD_BEFORE.search(before)
    unit_before = word is not None and word.group() in UNITS
    unit = word.group() if word is not None and unit_before else ""
    if sign == "^":  # s^−1, m^²: the power's sign, after the caret and any blanks
        power = _past_blanks(text, at + 1)
        if text[power:power + 1] == _MINUS:
            return _minus_sign(power)
        if text[power:power + 1] in _SUPERSCRIPTS:
            return _superscript(text, power, unit + "^",
                                in_unit or unit_before or _unit_group_ends(before))
        return None
    if sign == _MINUS:  # no place takes it: a number, a power or an operator
        return _minus_sign(at)
    if not sign or sign not in _MICRO + _DEGREE + _DOT + "".join(_SUPERSCRIPTS):
        return None
    if sign in _SUPERSCRIPTS:
        return _superscript(text, at, unit, in_unit or unit_before or _unit_group_ends(before))
    if not (in_unit or unit_before or before[-1:].isdigit()
            or before.endswith((".", "/", "*", "("))):
        return None
    # N × m: the unit after a product's sign and any blanks (after blanks only a unit: in
    # 'N × gain' the sign may be meant as '*' between a quantity and a name); µm: the micro
    # sign is the unit's first letter.
    start = _past_blanks(text, at + 1) if sign in _DOT else at + 1
    letters = _LETTERS.match(text, start)
    after = letters.group() if letters is not None else ""
    if start > at + 1 and after not in UNITS:
        after = ""
    if sign in _MICRO:
        written, ascii_text = sign + after, "u" + after
        if ascii_text in UNITS:
            return UnitError(f"'{written}' is written '{ascii_text}': units are ASCII letters, "
                             "'u' for micro", at)
        return UnitError(f"'{written}' is '{ascii_text}' in ASCII, which is no unit either: "
                         f"{unknown_unit(ascii_text).message}", at)
    if sign in _DEGREE:
        return UnitError(f"'{sign}' is written 'deg': units are ASCII letters ('90 deg', "
                         "'2 deg/s')", at)
    if word is not None and unit_before and after:
        return UnitError(f"'{word.group()}{sign}{after}' is written '{word.group()} {after}': "
                         "a product of units is a blank or '*'", at)
    return None


def _past_blanks(text: str, at: int) -> int:
    """The index of the first character at or after ``at`` that is no blank."""
    return at + len(text[at:]) - len(text[at:].lstrip(" \t"))


def _unit_group_ends(before: str) -> bool:
    """``before`` ends in a parenthesised group of units (``(N m)``), not a call or an
    expression (``abs(z)``, ``(z + 1 mm)``): a power after it is a unit's."""
    if not before.endswith(")"):
        return False
    depth = 0
    for i in range(len(before) - 1, -1, -1):
        depth += {")": 1, "(": -1}.get(before[i], 0)
        if depth == 0:
            inner, ahead = before[i + 1:-1], before[:i].rstrip(" \t")
            words = re.findall(r"[A-Za-z]+", inner)
            return (bool(words) and all(w in UNITS for w in words)
                    and not re.search(r"[^A-Za-z0-9.^/* \t-]", inner)
                    and not ahead[-1:].isalpha() and not ahead[-1:] == "_")
    return False


def _minus_sign(at: int) -> UnitError:
    return UnitError(f"'{_MINUS}' (a minus sign) is written '-' in ASCII ('-5 mm', 's^-1', "
                     "'z - 2 mm')", at)


def _superscript(text: str, at: int, unit: str, in_place: bool) -> UnitError | None:
    """:func:`non_ascii_sign` of the superscripts from ``text[at]`` (``²``, ``⁻¹``) after
    ``unit`` (the unit symbol just before them, with the ``^`` when one was written before
    them, ``m^²``; or ``""``); None where no unit is (``in_place`` False: ``x²`` in a
    condition is no unit)."""
    if not in_place:
        return None
    power = _POWER.match(text, at)
    assert power is not None  # text[at] is one
    written = power.group()
    ascii_power = "".join(_SUPERSCRIPTS[c] for c in written)
    if not ascii_power.lstrip("-").isdigit():
        return UnitError(f"'{unit}{written}' is no power: a power of a unit is '^' and a "
                         "whole number ('m/s^2', 's^-1')", at)
    return UnitError(f"'{unit}{written}' is written '{unit.removesuffix('^')}^{ascii_power}': "
                     "units are ASCII letters, and a power is '^' ('m/s^2', 's^-1')", at)


def parse_unit(text: str, offset: int = 0) -> tuple[float, Dims]:
    """Scale to SI and dimension of unit text (``"mm/s"``, ``"N m"``, ``"/s"``).

    ``offset`` is added to error offsets, for callers that parse a unit inside longer text.
    An empty text is dimensionless with scale 1.
    """
    if text.strip() == "":
        return 1.0, DIMENSIONLESS
    parser = _UnitParser(text, offset)
    scale, dims = parser.parse()
    rest = parser._peek()
    if rest is not None:
        raise UnitError(f"unbalanced ')' in unit {text.strip()!r}", offset + rest[2])
    return scale, dims


def normalize_unit_text(text: str) -> str:
    """The unit as written, with runs of blanks collapsed to one space."""
    return " ".join(text.split())


def parse_quantity(text: str) -> Quantity:
    """Read ``"-3 mm"``, ``"0.5 mm/s/N"``, ``"8 /s"`` or a bare number into a Quantity."""
    m = _NUMBER.match(text)
    if m is None:
        start = len(text) - len(text.lstrip())
        if text[start:start + 1] == _MINUS:  # −5 mm
            raise _minus_sign(start)
        raise UnitError(
            f"expected a number with a unit, e.g. '10 mm', got {text.strip()!r}",
            len(text) - len(text.lstrip()),
        )
    written = float(m.group(1))
    unit = text[m.end():]
    scale, dims = parse_unit(unit, m.end())
    return Quantity(written * scale, dims, normalize_unit_text(unit), written)


def dims_unit(dims: Dims) -> str:
    """The unit in which :func:`format_quantity` shows a dimension."""
    if dims in _DISPLAY:
        return _DISPLAY[dims][0]
    names = ("m", "kg", "s", "rad")
    return " ".join(n if e == 1 else f"{n}^{e}" for n, e in zip(names, dims, strict=True) if e)


def dims_noun(dims: Dims) -> str:
    """``"a force"`` for FORCE; ``"a quantity"`` for a dimension without a name."""
    return _DISPLAY[dims][1] if dims in _DISPLAY else "a quantity"


def dims_words(dims: Dims) -> str:
    """``"a force [N]"``: the dimension in words with its unit, for messages."""
    unit = dims_unit(dims)
    return f"{dims_noun(dims)} [{unit}]" if unit else dims_noun(dims)


# Units with scale 1 per dimension, for values no decimal in the readable unit gives exactly.
_SI_UNIT: dict[Dims, str] = {
    LENGTH: "m",
    ANGLE: "rad",
    VELOCITY: "m/s",
    ANGULAR_VELOCITY: "rad/s",
    FORCE_GAIN: "m/s/N",
    TORQUE_GAIN: "rad/s/(N m)",
    ANGULAR_STIFFNESS: "N m/rad",
    TIME: "s",
}


_LONG_DIGITS = 12
"""Characters of a number in the readable unit past which the SI unit is tried instead."""


def _shortest(value_si: float, scale: float) -> str | None:
    """The shortest decimal text ``w`` with ``w * scale == value_si`` exactly, if any."""
    for digits in range(1, 18):
        candidate = float(f"{value_si / scale:.{digits}g}")
        if candidate * scale == value_si:
            text = repr(candidate)
            # repr keeps "20.0"; a quantity reads better as "20".
            return text[:-2] if text.endswith(".0") else text
    return None


def format_frequency(value_hz: float) -> str:
    """A frequency as a task file writes it: ``2 Hz`` (``format_quantity`` says ``2 /s``)."""
    return f"{value_hz:.12g} Hz"


def format_quantity(value_si: float, dims: Dims) -> str:
    """Readable text for an SI value, exact enough that parse_quantity reads it back.

    Lengths in mm, angles in deg, forces in N, torques in N m, velocities in mm/s or deg/s,
    times in s (ms below one second); other dimensions in SI base units. A value that no
    decimal in the readable unit gives exactly, or gives only with a long tail, is shown in
    the SI unit (``rad``, ``m``) when that is shorter.
    """
    unit = dims_unit(dims)
    if dims == TIME and value_si != 0 and abs(value_si) < 1:
        unit = "ms"
    number = _shortest(value_si, parse_unit(unit)[0])
    si_unit = _SI_UNIT.get(dims, unit)
    if number is None or (len(number) > _LONG_DIGITS and si_unit != unit):
        # Exact in the readable unit only with a long tail (1 N m/rad is 0.0174532925... N
        # m/deg): the SI unit, where that is shorter.
        si_number = _shortest(value_si, parse_unit(si_unit)[0]) or repr(value_si)
        if number is None or len(si_number) < len(number):
            unit, number = si_unit, si_number
    if unit.startswith("/"):
        return f"{number} {unit}"
    return f"{number} {unit}".strip()
