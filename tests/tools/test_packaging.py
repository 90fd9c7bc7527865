"""What a wheel of snapfit holds: every package and every data file the code reads.

An editable install (the README's) reads the checkout, so a package or a grammar missing
from pyproject.toml's setuptools tables shows only in a wheel: snapfit.prepare once did.
These tests read those tables and hold them to the source tree, without building a wheel.
"""

from __future__ import annotations

import fnmatch
import tomllib

from setuptools import find_packages

from tests.paths import ROOT

ROOTS = ("dsl", "solver", "runtime", "sim", "learn", "snapfit")


def _setuptools() -> dict[str, object]:
    with (ROOT / "pyproject.toml").open("rb") as fh:
        table: dict[str, object] = tomllib.load(fh)["tool"]["setuptools"]
    return table


def _source_packages() -> set[str]:
    return {
        ".".join(init.parent.relative_to(ROOT).parts)
        for root in ROOTS
        for init in (ROOT / root).rglob("__init__.py")
        if "__pycache__" not in init.parts
    }


def test_the_wheel_has_every_package_of_the_source_tree() -> None:
    find = _setuptools()["packages"]
    assert isinstance(find, dict), "packages are found ([tool.setuptools.packages.find])"
    found = set(find_packages(str(ROOT), include=find["find"]["include"]))  # type: ignore[index]
    assert found == _source_packages()


def test_the_wheel_has_every_data_file_of_the_packages() -> None:
    data = _setuptools()["package-data"]
    assert isinstance(data, dict)
    missing = []
    for package in sorted(_source_packages()):
        folder = ROOT / package.replace(".", "/")
        for path in folder.iterdir():
            if path.is_file() and path.suffix not in (".py", ".pyc"):
                patterns = data.get(package, [])
                if not any(fnmatch.fnmatch(path.name, p) for p in patterns):
                    missing.append(f"{package}: {path.name}")
    assert missing == []


def test_every_root_package_says_it_is_typed() -> None:
    assert [r for r in ROOTS if not (ROOT / r / "py.typed").is_file()] == []
