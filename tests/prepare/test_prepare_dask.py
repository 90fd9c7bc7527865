"""prepare --scheduler: the same trials on a Dask cluster give the same rows as the local
pool (each trial depends on its seed alone; the workers run the very function the pool
runs). One round, one trial per pair: five trials."""

from __future__ import annotations

from pathlib import Path

import pytest

from snapfit.cli import main
from snapfit.prepare.dataset import read_dataset
from tests.prepare.test_elements import PEG_TASK
from tests.sweep.conftest import local_cluster


def _rows(out: Path, *backend: str) -> list[dict[str, object]]:
    args = ["prepare", str(PEG_TASK), "--per-pair", "1", "--concept", "1", "--rounds", "1",
            "--out", str(out), *backend]
    assert main(args) == 0
    (folder,) = out.iterdir()
    header, rows = read_dataset(folder / "dataset.jsonl")
    assert header["prepared_states"] == ["S0"]
    return rows


def test_dask_rows_equal_local_rows(tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    local = _rows(tmp_path / "local", "--workers", "1")
    (tmp_path / "dask").mkdir()
    with local_cluster(tmp_path / "dask") as cluster:
        remote = _rows(tmp_path / "remote", "--scheduler", cluster.address)
    assert len(local) == 5
    assert remote == local
