"""A sweep folder's ``sweep.json``: what the sweep was asked (its task text, seeds,
overrides), the one reader of it for every tool that reads it back (``sweep --resume``,
``learn approach``), so they cannot disagree about what the file says or how a defect of
it is worded.

It sits in ``learn`` (which imports only ``dsl``) because both readers may import it:
``snapfit.sweep`` writes and resumes the folder, ``learn.approach_data`` reads its task
text as training data; as :mod:`learn.run_summary` is the one check of a run's summary.
"""

from __future__ import annotations

import json
import shlex
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from dsl.embedded import EmbeddedTask, kept_task_file
from dsl.json_files import JsonFileError, read_json_file
from dsl.key_paths import key_path
from dsl.versioned import VersionedFileError, check_versioned
from learn.errors import SweepManifestError
from learn.provenance import text_sha256

MANIFEST = "sweep.json"
MANIFEST_FORMAT = "snapfit-sweep"
MANIFEST_VERSION = 1
WHAT = "a sweep manifest"
"""sweep.json as a refusal names it (``a folder, not a sweep manifest``)."""
NOT_A_SWEEP = "give a folder that 'assembly-run sweep' made"
"""What a refusal of a folder that is no sweep's asks for."""


@dataclass(frozen=True)
class Manifest:
    """What a sweep was asked to do: enough to resume it without the original command."""

    task: str
    file: str
    source: str
    seeds: tuple[int, ...]
    vary: tuple[tuple[str, str], ...]
    traces: bool
    params: tuple[tuple[str, str], ...] = ()
    """``--param NAME=VALUE`` overrides, as (name, value text) pairs."""
    misclassify: float = 0.0
    """``--misclassify P``: a tree's label-swap probability (absent in older manifests)."""
    replan: bool = True
    """False with ``--no-replan`` (absent in older manifests: True)."""
    cwd: str = ""
    """The working folder ``file`` was typed in, absolute (absent in older manifests)."""

    @property
    def source_sha256(self) -> str:
        """sha256 of the task text the sweep ran (a model learned on it records it:
        :func:`learn.provenance.text_sha256`)."""
        return text_sha256(self.source)

    @property
    def task_file(self) -> str:
        """Where the text is read as from (:func:`dsl.embedded.kept_task_file`)."""
        return kept_task_file(self.file, self.cwd)

    def task_text(self, where: Path | str) -> EmbeddedTask:
        """The task text the sweep runs, where it is kept: a refusal of it names the
        manifest ``where`` and its key ``source``, not the task file it was read from
        (which may be fine, changed or gone)."""
        return EmbeddedTask(self.source, self.task_file, str(where), "source")

    def to_json(self) -> dict[str, Any]:
        return {"format": MANIFEST_FORMAT, "version": MANIFEST_VERSION, "task": self.task,
                "file": self.file, "seeds": list(self.seeds),
                "vary": {k: v for k, v in self.vary}, "traces": self.traces,
                "params": {k: v for k, v in self.params},
                "misclassify": self.misclassify, "replan": self.replan,
                "cwd": self.cwd, "source": self.source}

    @classmethod
    def from_json(cls, data: Any, where: Path | str) -> Manifest:
        """The manifest in ``data`` (the parsed ``where``); a :class:`SweepManifestError`
        at ``where``: of another format or version in the words of every versioned file
        (:func:`dsl.versioned.check_versioned`), naming the key when a key is missing or of
        another type (a hand edit: ``"seeds": "0"`` ran seed 0 and ``"traces": "no"`` kept
        traces)."""
        try:  # the words of every versioned file: which of the two is wrong
            data = check_versioned(data, MANIFEST_FORMAT, MANIFEST_VERSION, WHAT,
                                   "assembly-run sweep")
        except VersionedFileError as e:
            raise SweepManifestError(where, e.reason) from None
        seeds = _key(data, "seeds", where, list, "a list of whole numbers")
        bad = next((i for i, s in enumerate(seeds)
                    if not isinstance(s, int) or isinstance(s, bool)), None)
        if bad is not None:  # the entry, not the list: a list of 1000 hides which one
            raise _bad_key(where, key_path("seeds", bad), "a whole number", seeds[bad])
        misclassify = _key(data, "misclassify", where, int | float, "a probability from 0 to 1",
                           0.0)
        if isinstance(misclassify, bool) or not 0.0 <= misclassify <= 1.0:
            raise _bad_key(where, "misclassify", "a probability from 0 to 1", misclassify)
        return cls(task=_key(data, "task", where, str, "a text"),
                   file=_key(data, "file", where, str, "a text"),
                   source=_key(data, "source", where, str, "a text"),
                   seeds=tuple(seeds), vary=_texts(data, "vary", where),
                   traces=_key(data, "traces", where, bool, "true or false"),
                   params=_texts(data, "params", where, {}),
                   misclassify=float(misclassify),
                   replan=_key(data, "replan", where, bool, "true or false", True),
                   cwd=_key(data, "cwd", where, str, "a text", ""))


def read_manifest(sweep_dir: Path) -> Manifest:
    """The manifest of the sweep folder ``sweep_dir``: its ``sweep.json`` read as every JSON
    file is (:func:`dsl.json_files.read_json_file`: a folder, a pipe, a file too large or
    not JSON refused in its words), then checked key by key (:meth:`Manifest.from_json`).
    Every refusal is a :class:`SweepManifestError` at the file; each caller words it as
    its own error (``sweep --resume``'s, ``learn approach``'s), the reason unchanged."""
    path = sweep_dir / MANIFEST
    try:
        data = read_json_file(path, WHAT,
                              missing=f"no such file, so not a sweep folder: {NOT_A_SWEEP}")
    except JsonFileError as e:
        raise SweepManifestError(path, str(e)) from None
    return Manifest.from_json(data, path)


_MISSING = object()


def _bad_key(where: Path | str, key: str, wanted: str, value: Any) -> SweepManifestError:
    shown = json.dumps(value, ensure_ascii=False)  # as the file writes it: "0", true, null
    shown = shown if len(shown) <= 60 else shown[:57] + "..."
    return SweepManifestError(where, f"{key}: not {wanted} (got {shown}); the manifest is "
                                     "the sweep's own record: undo the edit, or start a new "
                                     "sweep")


def _key(data: dict[str, Any], key: str, where: Path | str, kind: Any, wanted: str,
         default: Any = _MISSING) -> Any:
    """``data[key]`` if it is a ``kind`` (``default`` where the key is absent and a default
    is given: a key older manifests lack)."""
    if key not in data:
        if default is _MISSING:
            raise SweepManifestError(where, f"no key '{key}' (a sweep's manifest has it); "
                                            f"{NOT_A_SWEEP}")
        return default
    value = data[key]
    if not isinstance(value, kind) or (kind is not bool and isinstance(value, bool)):
        raise _bad_key(where, key, wanted, value)
    return value


def _texts(data: dict[str, Any], key: str, where: Path | str,
           default: Any = _MISSING) -> tuple[tuple[str, str], ...]:
    """``data[key]``: an object of texts (``vary``, ``params``) as (name, text) pairs."""
    value = _key(data, key, where, dict, "an object of name: text", default)
    for name, text in value.items():
        if not isinstance(text, str):
            raise _bad_key(where, key_path(key, name), "a text", text)
    return tuple(value.items())


def resume_command(sweep_dir: Path | str) -> str:
    """The command that finishes the sweep in ``sweep_dir``, as a shell takes it (a folder
    with a blank quoted): the one every message that names it gives."""
    return f"assembly-run sweep --resume {shlex.quote(str(sweep_dir))}"


def unrun_note(sweep_dir: Path | str, unrun: int, asked: int, used: str,
               again: str = "learn again") -> str:
    """The note on a sweep whose ``unrun`` of ``asked`` seeds have no run (``used``: what was
    made of the other runs, "the profiles are fitted on the other 10"; ``again``: what to
    do once they are there, "learn again" or "evaluate again")."""
    return (f"note: {unrun} of the sweep's {asked} seeds have no run under runs/ (the sweep "
            f"was stopped before them, or their folders were moved out): {used}; for all of "
            f"them, finish the sweep with '{resume_command(sweep_dir)}' and {again}")


__all__ = ["MANIFEST", "MANIFEST_FORMAT", "MANIFEST_VERSION", "Manifest", "read_manifest",
           "resume_command", "unrun_note"]
