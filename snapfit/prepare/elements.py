"""The five task elements of the 2D peg-in-hole, written as plain states (`.task` text).

One module holds their definitions, so that task elements as a language construct can take
their place later without touching the preparatory trials: everything else asks this
module for an element's state text (:func:`element_state`) and for why a visit of it ended
(:func:`end_reason`).

The values start from the paper's table 1 (docs/peg_in_hole.md) and are retuned for the
simulated arm where it needs it; each retune says why:

- **Downward** is the state of ``tasks/peg_downward.task``, unchanged (the reasons are in
  that file: a 12 N force setpoint drives the 5 mm step, y and theta compliant). Tried and
  measured, not kept: at half the z gain (6 mm/s) with an 8 N stop its impact on the floor
  peaks at 18 N unfiltered instead of 36 N, but its first touch of the chamfer trips the
  40 N raw-force limit in 3 of 100 trials, and the tree designed on it inserted less
  (docs/peg_tree.md).
- **Left, Right** slide 5 mm in -y / +y under y force control, target 5 N (the paper's):
  5 mm/s in free space at 1 mm/s/N, stopping against a wall where it feels 5 N. z presses
  with 2 N (force control), so the peg keeps the contact it slides along and drops into
  the slot when it comes over it; theta is compliant as in Downward. Against a wall the
  slide rests at its 5 N target, under the 10 N threshold: the element then ends on its
  time bound (``timeout``, 1.5 s: the 5 mm step takes 1 s in free space).
- **CW, CCW** turn theta by -1 deg / +1 deg at 2 deg/s (velocity control, 0.5 s), about the
  peg's bottom centre (the chain's ``peg_tip`` frame); y compliant as in Downward, z
  pressing with 2 N as in Left and Right.
- Every element also ends when ``Fz`` passes 10 N, ``|Fy|`` 10 N or ``|Mtheta|`` 1 N m
  (the paper's 10 N m is about its own reference; about the flange, 100 mm above the
  peg's bottom, 10 N of side force is 1 N m).

Stops are checked in the order listed, the step first: the first that holds names the end
reason (``step``, ``Fz``, ``Fy``, ``Mtheta``; ``timeout`` for the time bound).
"""

from __future__ import annotations

from dataclasses import dataclass

from dsl.errors import SnapfitError


@dataclass(frozen=True)
class Stop:
    """One way an element ends: ``reason`` (the dataset's ``end_reason``) when ``condition``
    (a `.task` condition) holds."""

    reason: str
    condition: str


@dataclass(frozen=True)
class Element:
    """A task element: its control (`.task` constraint lines), its stops, its time bound."""

    name: str
    description: str
    constraints: tuple[str, ...]
    """One `.task` constraint line per output (``move y at 5 mm/s``, ``force z ...``)."""
    stops: tuple[Stop, ...]
    timeout_s: float
    """The element's time bound [s]: it ends there if no stop fired."""


_THRESHOLDS = (Stop("Fz", "Fz > 10 N"), Stop("Fy", "abs(Fy) > 10 N"),
               Stop("Mtheta", "abs(Mtheta) > 1 N m"))
_THETA_COMPLIANT = "compliant theta stiffness 100 N m/deg gain 0.02 deg/s/(N m)"
_Y_COMPLIANT = "compliant y stiffness 0.01 N/m gain 0.5 mm/s/N"
_Z_PRESS = "force z 2 N gain 1 mm/s/N"
TIMEOUT_REASON = "timeout"


def _slide(name: str, sign: int) -> Element:
    # A force setpoint is the force the tool should feel: +5 N moves it to -y (Left).
    return Element(
        name, f"{name}: slide 5 mm in {'-' if sign < 0 else '+'}y, y force-controlled to 5 N.",
        (f"force y {-sign * 5} N gain 1 mm/s/N", _Z_PRESS, _THETA_COMPLIANT, "hold x phi psi"),
        (Stop("step", f"travel(y) {'<' if sign < 0 else '>'} {sign * 5} mm"), *_THRESHOLDS),
        1.5)


def _turn(name: str, sign: int) -> Element:
    return Element(
        name, f"{name}: turn theta by {sign} deg about the peg's bottom centre.",
        (_Y_COMPLIANT, _Z_PRESS, f"move theta at {sign * 2} deg/s", "hold x phi psi"),
        (Stop("step", f"travel(theta) {'<' if sign < 0 else '>'} {sign} deg"), *_THRESHOLDS),
        1.5)


DOWNWARD = Element(
    "Downward", "Downward: 5 mm down, y and theta compliant, until the step or a threshold.",
    (_Y_COMPLIANT, "force z 12 N gain 1 mm/s/N", _THETA_COMPLIANT, "hold x phi psi"),
    (Stop("step", "travel(z) < -5 mm"), *_THRESHOLDS), 3.0)

ELEMENTS: dict[str, Element] = {e.name: e for e in (
    _slide("Left", -1), _slide("Right", 1), DOWNWARD, _turn("CW", -1), _turn("CCW", 1))}
"""The five elements, by name, in the order the dataset lists them."""


class UnknownElementError(SnapfitError):
    """A name that is not one of :data:`ELEMENTS`."""


def element(name: str) -> Element:
    """The element called ``name``."""
    try:
        return ELEMENTS[name]
    except KeyError:
        raise UnknownElementError(f"unknown task element '{name}'; elements are "
                                  f"{', '.join(ELEMENTS)}") from None


def element_state(el: Element, state: str, then: str) -> str:
    """``el`` as one `.task` state named ``state``, every stop and the timeout going to
    ``then``."""
    lines = [f'state {state} "{el.description}":']
    lines += [f"    {c}" for c in el.constraints]
    lines += [f"    until {s.condition} -> {then}" for s in el.stops]
    lines.append(f"    timeout {el.timeout_s:g} s -> {then}")
    return "\n".join(lines) + "\n"


def end_reason(el: Element, exit_text: str) -> str:
    """Why a visit of ``el`` ended, from the visit's exit (the condition's text as the
    executor reports it, or its timeout)."""
    for s in el.stops:
        if exit_text.strip() == s.condition:
            return s.reason
    if "time" in exit_text:
        return TIMEOUT_REASON
    raise UnknownElementError(f"element {el.name} ended on '{exit_text}', none of its stops")
