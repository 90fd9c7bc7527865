"""The search patterns of ``.task`` states: ``spiral X Y pitch P speed V radius R [gain G]``
and ``wiggle OUT amplitude A frequency F [gain G]`` (docs/language.md, "Search patterns").

Their key paths are the YAML ones (``states.s.constraints.x.spiral``, ``...psi.wiggle``),
so the formatter and ``dsl.checks`` treat them like any other constraint.
"""

from __future__ import annotations

from typing import Any

from lark import Token, Tree

from dsl.control_modes import SpiralMode, WiggleMode
from dsl.fields import q_of
from dsl.text.reader import Builder

PATTERNS = ("spiral", "wiggle")


def _gain(b: Builder, tree: Any, path: str) -> dict[str, float]:
    if tree is None:
        return {}
    q = q_of(SpiralMode, "gain_per_s")
    return {"gain_per_s": b.field_value(tree.children[0], f"{path}.gain", q)}


def read_pattern(b: Builder, tree: Tree[Token], path: str) -> Any:
    """The constraint of a ``spiral`` or ``wiggle`` line (on its first output)."""
    args = tree.children
    if tree.data == "spiral":
        fields: dict[str, Any] = {"partner": str(args[1])}
        for arg, field in zip(args[2:5], ("pitch_m", "speed_m_s", "radius_m"), strict=True):
            q = q_of(SpiralMode, field)
            fields[field] = b.field_value(arg, f"{path}.{q.key}", q)
        return b.build(SpiralMode, {**fields, **_gain(b, args[5], path)}, tree, path)
    amplitude = b.keep(args[1], f"{path}.wiggle", q_of(WiggleMode, "amplitude_si"))
    q = q_of(WiggleMode, "frequency_hz")
    fields = {"amplitude_si": amplitude,
              "frequency_hz": b.field_value(args[2], f"{path}.frequency", q)}
    return b.build(WiggleMode, {**fields, **_gain(b, args[3], path)}, tree, path)
