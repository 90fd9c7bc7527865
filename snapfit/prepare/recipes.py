"""Recipes: how the preparatory trials bring the peg into a contact state.

A recipe is a prefix of plain states: the approach to a point above the hole (a y offset
and a tilt from the nominal hole centre), a moment's settling, then task elements (mostly
one Downward), each followed by a rest while the contacts settle. The trial's element runs
after the prefix. Where the declared uncertainty of the part is wider than the state allows
(the peg inside the slot needs its centre within 0.2 mm of the slot's, the part's position
is uncertain by 2 mm), the recipe narrows the part's sampled pose (``part``): the
preparatory trials are the designer's experiments, and the simulation, like an operator
setting the part by hand, may place it. That is physically the same as approaching with an
offset from the true part. The element itself then runs on what the robot senses, and the
ground truth (never the recipe) says which state the peg was really in.

Offsets are in the hole frame: y across the slot, left = -y; the part at ``part_y`` puts
the peg at ``approach_y - part_y`` from the slot's centre. Theta is the task's output (the
rotation about x at the peg's bottom): positive theta puts the peg's left corner lowest
(``tests/snapfit/test_prepare_recipes.py`` checks each recipe against the truth).
"""

from __future__ import annotations

from dataclasses import dataclass

from dsl.tree_lowering import SETTLE_S
from snapfit.prepare.elements import ELEMENTS, element_state

REST_S = SETTLE_S
"""How long the peg is held still after each element: the settled state is the one the
next element starts from (docs/peg_in_hole.md, "Why the rest"). The tree's settle after
each element (``dsl.tree_lowering.SETTLE_S``), one constant: the runtime's next element
starts from the state the trials measured."""
APPROACH_Z_MM = 2.0
"""The approach height of the peg's bottom over the nominal top surface [mm] (S0)."""

TRIAL_STATE = "trial"
"""The state of the element under trial in every generated task."""


@dataclass(frozen=True)
class Recipe:
    """How to reach ``state``: approach offset and tilt, part pose overrides, elements."""

    state: str
    approach_y_mm: float = 0.0
    approach_theta_deg: float = 0.0
    part: tuple[tuple[str, str], ...] = ()
    """Overrides of the part's sampled pose, ``(uncertainty, range text)`` as ``--vary``."""
    then: tuple[str, ...] = ("Downward",)
    """Elements run after the approach (each followed by a rest)."""


def _mirror(r: Recipe, state: str) -> Recipe:
    """The recipe of the mirror state (left <-> right): y, theta and part_y negated."""
    def flip(name: str, text: str) -> str:
        if name != "part_y":
            return text
        inner = text[text.index("(") + 1:text.rindex(")")]
        lo, hi = (-float(v.strip().removesuffix("mm")) for v in inner.split(","))
        return f"uniform({min(lo, hi):g} mm, {max(lo, hi):g} mm)"
    swap = {"Left": "Right", "Right": "Left", "CW": "CCW", "CCW": "CW"}
    return Recipe(state, -r.approach_y_mm, -r.approach_theta_deg,
                  tuple((k, flip(k, v)) for k, v in r.part),
                  tuple(swap.get(e, e) for e in r.then))


def _uniform(lo_mm: float, hi_mm: float) -> str:
    return f"uniform({lo_mm:g} mm, {hi_mm:g} mm)"


_CENTRED = (("part_y", _uniform(-0.05, 0.05)),)
_NEAR = (("part_y", _uniform(-0.5, 0.5)),)
_LEFT: tuple[Recipe, ...] = (
    Recipe("S1", -3.0, 2.0),
    Recipe("S3", -3.0, -2.0),
    Recipe("S5", -3.0, 0.0, (("part_theta", "0 deg"),)),
    Recipe("S7", 0.0, 0.0, (("part_y", _uniform(0.75, 0.85)),)),
    Recipe("S10", 0.0, -1.0, _CENTRED, ("Downward", "Left")),
    Recipe("S12", 0.0, 1.0, _CENTRED, ("Downward", "Left")),
    Recipe("S16", 0.0, 0.0, (*_CENTRED, ("part_theta", "0 deg")), ("Downward", "Left")),
    Recipe("S19", -12.5, -2.0, _NEAR),
    Recipe("S21", -12.5, 0.0, (*_NEAR, ("part_theta", "0 deg"))),
)
_MIRRORS = {"S1": "S2", "S3": "S4", "S5": "S6", "S7": "S8", "S10": "S11", "S12": "S13",
            "S16": "S17", "S19": "S20", "S21": "S22"}

RECIPES: dict[str, Recipe] = {
    r.state: r for r in (
        Recipe("S0", then=()),
        *_LEFT, *(_mirror(r, _MIRRORS[r.state]) for r in _LEFT),
        Recipe("S9", 0.0, 0.0, (*_CENTRED, ("part_theta", "0 deg"))),
    )}
"""One recipe per contact state the trials can start from (the goal S18 is not one)."""


def states_text(recipe: Recipe, element: str) -> str:
    """The `.task` states of one trial: the recipe's prefix, then ``element`` in
    :data:`TRIAL_STATE`, a rest, ``done``; every time bound of the prefix leads to
    ``failed``."""
    out = ["start approach", "final done success, failed failure", ""]
    first = "settle"
    out.append(f'state approach "Go above the hole, offset {recipe.approach_y_mm:g} mm in y, '
               f'tilted {recipe.approach_theta_deg:g} deg.":\n'
               f"    move x to 0 mm\n    move y to {recipe.approach_y_mm:g} mm\n"
               f"    move z to {APPROACH_Z_MM:g} mm\n    move phi to 0 deg\n"
               f"    move psi to 0 deg\n    move theta to {recipe.approach_theta_deg:g} deg\n"
               "    until abs(error(y)) < 0.05 mm and abs(error(z)) < 0.05 mm and "
               f"abs(error(theta)) < 0.05 deg -> {first}\n    timeout 4 s -> failed\n")
    steps = [*recipe.then]
    names = [f"prefix_{i}" for i in range(len(steps))]
    after_settle = names[0] if names else TRIAL_STATE
    out.append(f'state settle "Hold still a moment.":\n    hold x y z phi psi theta\n'
               f"    until time_in_state > 0.2 s -> {after_settle}\n    timeout 1 s -> failed\n")
    for i, (name, el) in enumerate(zip(names, steps, strict=True)):
        nxt = names[i + 1] if i + 1 < len(names) else TRIAL_STATE
        out.append(element_state(ELEMENTS[el], name, f"{name}_rest"))
        out.append(_rest(f"{name}_rest", nxt))
    out.append(element_state(ELEMENTS[element], TRIAL_STATE, "after"))
    out.append(_rest("after", "done"))
    return "\n".join(out)


def _rest(name: str, then: str) -> str:
    return (f'state {name} "Hold still while the contacts settle.":\n'
            f"    hold x y z phi psi theta\n"
            f"    until time_in_state > {REST_S:g} s -> {then}\n    timeout 1 s -> failed\n")
