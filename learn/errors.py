"""The learning package's errors: one root (a model or a training folder that cannot be used)
and the subclasses that say which."""

from __future__ import annotations

from pathlib import Path

from dsl.errors import SnapfitError


class ModelError(SnapfitError):
    """``path``: the file or folder at fault; ``reason``: what is wrong with it, in words."""

    def __init__(self, path: Path | str, reason: str) -> None:
        super().__init__(f"{path}: {reason}")
        self.path = str(path)
        self.reason = reason


class ApproachDataError(ModelError):
    """A sweep folder cannot be read as training data for the approach model."""


class ApproachModelError(ModelError):
    """An approach model file cannot be used (unreadable, other format or version)."""


class SweepManifestError(ModelError):
    """A sweep folder's ``sweep.json`` cannot be read as its manifest (not there, not JSON,
    another format or version, a key missing or of another type)."""
