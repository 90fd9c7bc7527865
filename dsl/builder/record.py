"""What a task builder remembers besides the model: where each part was written, and problems.

``positions`` maps key paths (``states.push.timeout``) to the caller's line, so a
``dsl.check`` diagnostic that has no node position of its own (a state without exits) is
still shown at the user's line. ``quantities`` keeps constraint quantities as written, for
the unit check against each output's dimension (``dsl.checks.setpoint_units``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from dsl.builder.caller import diagnostic
from dsl.builder.quantities import Quantity
from dsl.errors import Diagnostic, SourcePos
from dsl.source_map import SourceMap
from dsl.units import Quantity as DslQuantity


@dataclass
class Record:
    """Positions, constraint quantities and structural problems of one task builder."""

    positions: dict[str, SourcePos] = field(default_factory=dict)
    quantities: dict[str, tuple[DslQuantity, SourcePos]] = field(default_factory=dict)
    problems: list[Diagnostic] = field(default_factory=list)

    def at(self, key_path: str, pos: SourcePos | None) -> None:
        if pos is not None:
            self.positions.setdefault(key_path, pos)

    def quantity(self, key_path: str, q: Quantity, pos: SourcePos | None) -> None:
        if pos is not None:
            self.quantities[key_path] = (
                DslQuantity(q.value_si, q.dims, q.unit_text, q.written), pos)

    def problem(self, message: str, pos: SourcePos | None, key_path: str = "",
                hint: str = "") -> None:
        self.problems.append(diagnostic(message, pos, key_path, hint))

    def source_map(self) -> SourceMap:
        return SourceMap(values=dict(self.positions))
