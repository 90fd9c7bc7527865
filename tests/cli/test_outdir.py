"""snapfit.outdir.refuse_existing: an output is refused before any work when it exists, has
no folder, or its folder takes no new file; the check leaves the folder as it was."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest

from snapfit.outdir import OutputExistsError, OutputPathError, refuse_existing


def test_a_writable_folder_passes_and_is_left_as_it_was(tmp_path: Path) -> None:
    (tmp_path / "mine.txt").write_text("keep")
    refuse_existing(tmp_path / "new.png", None, "")
    assert [p.name for p in tmp_path.iterdir()] == ["mine.txt"]
    with pytest.raises(OutputExistsError, match="exists; nothing is ever overwritten"):
        refuse_existing(tmp_path / "mine.txt")


def test_a_folder_that_takes_no_new_file_is_refused(tmp_path: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    """The folder exists but refuses a file (read-only, /proc, or no permission: root is
    let write everywhere by os.access, so the check makes a file): refused naming it."""
    def refused(*args: object, **kwargs: object) -> tuple[int, str]:
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(os, "geteuid", lambda: 0, raising=False)  # root: the probe decides
    monkeypatch.setattr(tempfile, "mkstemp", refused)
    with pytest.raises(OutputPathError) as e:
        refuse_existing(tmp_path / "g.png")
    assert str(e.value) == (f"cannot write {tmp_path / 'g.png'}: the folder {tmp_path} takes "
                            "no new file (Permission denied); give a path in a folder you "
                            "can write")


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0,
                    reason="root writes into a folder without write permission")
def test_a_folder_without_write_permission_is_refused(tmp_path: Path) -> None:
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        with pytest.raises(OutputPathError, match="takes no new file"):
            refuse_existing(folder / "g.png")
    finally:
        folder.chmod(0o700)


def test_a_probe_that_cannot_be_removed_lets_the_command_go_on(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """An append-only folder takes the probe but lets none be removed: the folder can be
    written, so the check passes (it was an internal error, exit 3); the probe stays."""
    def kept(path: object) -> None:
        raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr(os, "geteuid", lambda: 0, raising=False)
    monkeypatch.setattr(os, "unlink", kept)
    refuse_existing(tmp_path / "g.png")
    assert [p.name[:20] for p in tmp_path.iterdir()] == [".assembly-run-probe-"]


def test_for_a_user_other_than_root_os_access_decides_and_nothing_is_made(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def no_probe(*args: object, **kwargs: object) -> tuple[int, str]:
        raise AssertionError("a probe file was made")

    monkeypatch.setattr(os, "geteuid", lambda: 1000, raising=False)
    monkeypatch.setattr(tempfile, "mkstemp", no_probe)
    refuse_existing(tmp_path / "g.png")
    monkeypatch.setattr(os, "access", lambda *a, **k: False)
    with pytest.raises(OutputPathError, match="takes no new file"):
        refuse_existing(tmp_path / "g.png")
