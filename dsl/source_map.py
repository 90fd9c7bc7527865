"""Where each key path of a task file is written: the source map a front end records.

Both syntaxes record, while they read, the position of each key path (``robot.ft_sensor``
-> line 21, column 15: the value; and the key's own position). ``dsl.load`` places the
diagnostics of its checks with it, and keeps it with the loaded task
(:attr:`dsl.model.Task.source_map`), so that a problem found after the load (the scene,
the robot model: ``dsl.relocate``) is shown at its key without reading the file again.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from dsl.errors import SourcePos


@dataclass
class SourceMap:
    """Where each key path sits in the file: the value's position and the key's."""

    values: dict[str, SourcePos] = field(default_factory=dict)
    keys: dict[str, SourcePos] = field(default_factory=dict)
    # Key paths whose value is a block (mapping or list): a problem with the whole block
    # (a state without exits) is shown at its key, not at its first line.
    blocks: set[str] = field(default_factory=set)

    def find(self, key_path: str) -> SourcePos | None:
        """The position of ``key_path``, or of its nearest recorded parent."""
        if key_path in self.blocks and key_path in self.keys:
            return self.keys[key_path]
        path = key_path
        while path:
            if path in self.values:
                return self.values[path]
            cut = max(path.rfind("."), path.rfind("["))
            path = path[:cut] if cut > 0 else ""
        return None


__all__ = ["SourceMap"]
