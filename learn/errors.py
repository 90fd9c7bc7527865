"""The one error of the learning package: a model or a training folder that cannot be used."""

from __future__ import annotations

from pathlib import Path

from dsl.errors import SnapfitError


class ModelError(SnapfitError):
    """``path``: the file or folder at fault; ``reason``: what is wrong with it, in words."""

    def __init__(self, path: Path | str, reason: str) -> None:
        super().__init__(f"{path}: {reason}")
        self.path = str(path)
        self.reason = reason
