"""Paths for tests of what the tools do when the file system says no."""

from __future__ import annotations

from pathlib import Path


def unwritable_folder(tmp_path: Path) -> Path:
    """A folder in which nothing can be created: a read-only one, or (for root, whom file
    modes do not stop) /proc, where the kernel refuses every new entry."""
    folder = tmp_path / "read-only"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        (folder / "probe").mkdir()
    except OSError:
        return folder
    (folder / "probe").rmdir()
    return Path("/proc")


ROOT = Path(__file__).resolve().parents[1]
"""The repository's root folder."""
TASKS = ROOT / "tasks"
"""The shipped task files."""
TASK_MODELS = TASKS / "models"


def beside_task_models(folder: Path) -> Path:
    """``folder``, with ``models`` linked to ``tasks/models``: the shipped e-stop task names
    its snap model ``models/snap.json`` relative to its own file (docs/learning.md), so an
    edited copy written into ``folder`` finds the same model there."""
    link = folder / "models"
    if not link.exists():
        link.symlink_to(TASK_MODELS, target_is_directory=True)
    return folder
