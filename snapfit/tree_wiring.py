"""The wiring of a tree's run: its observation model, classifier and router.

A task with a ``tree`` names its observation model (``tree observations "FILE"``, a
versioned JSON file, relative to the task file's folder). The classifier is the
observation model's ``dsl.observation_model.classify(model, element, series)``, where
``model`` is what ``dsl.observation_model.load(path)`` returns; until that module is
there, running a tree needs a classifier given in code (``TreeRouter(task, classify)``,
``runtime.tree``). Missing pieces are bad input (exit 2), said once, before the run.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from dsl.errors import Diagnostic, TaskFileError
from dsl.model import Task
from runtime.tree import Classifier, TreeRouter


def observations_path(task: Task) -> Path | None:
    """The tree's observation model file, relative ones against the task file's folder."""
    if task.tree is None or task.tree.observations is None:
        return None
    path = Path(task.tree.observations).expanduser()
    if not path.is_absolute() and task.pos is not None and task.pos.file:
        path = Path(task.pos.file).parent / path
    return path.absolute()


def _refuse(task: Task, why: str) -> TaskFileError:
    pos = task.tree.pos if task.tree is not None else task.pos
    return TaskFileError([Diagnostic(why, pos, "tree.observations")])


def model_classifier(task: Task) -> Classifier:
    """The classifier of the task's observation model (module docstring)."""
    path = observations_path(task)
    if path is None:
        raise _refuse(task, "the tree names no observation model: write "
                      "'tree observations \"MODEL.json\":' (assembly-run learn observation)")
    if not path.is_file():
        raise _refuse(task, f"no observation model at {path} (a relative path is taken from "
                      "the task file's folder)")
    try:
        om: Any = importlib.import_module("dsl.observation_model")
    except ImportError:
        raise _refuse(task, "this snapfit cannot read observation models yet "
                      "(dsl.observation_model is missing)") from None
    model = om.load(path)

    def classify(element: str, series: Mapping[str, np.ndarray]) -> str:
        return str(om.classify(model, element, series))

    return classify


def tree_router(task: Task, seed: int, misclassify: float = 0.0,
                classifier: Classifier | None = None) -> TreeRouter | None:
    """A fresh router for one run of ``task`` (None for a task without a tree)."""
    if task.tree is None:
        return None
    return TreeRouter(task, classifier or model_classifier(task), misclassify=misclassify,
                      seed=seed)


__all__ = ["model_classifier", "observations_path", "tree_router"]
