"""The wiring of a tree's run: its observation model, classifier, belief and re-planner.

A task with a ``tree`` names its observation model (``tree observations "FILE"``, a
versioned JSON file, relative to the task file's folder), read by
``dsl.observation_model.load``. The classifier is ``dsl.observation_model.classify`` on
it, the router tracks its belief with the same model, and the re-plan hook is the tree
designer run online (``learn.tree_design.replan(model, belief, depth)``; the runtime does
not import learn, so the hook is wired here). For the peg scene the router also gets the
kinematic sense (``snapfit.pose_sense``: the belief over contact state and part pose, and
the goal test, from the measured pose). A missing or unreadable model is bad input
(exit 2), said once, before the run, at the tree's position; so is a tree the model does
not fit, at the name: a branch label the model does not give its element (the classifier
never says it, so the branch is never taken), a state of the tree's belief the model
does not name (a misspelt one, whose mass the router's belief dropped).
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from dsl import observation_model as om
from dsl.builder.caller import source_line
from dsl.errors import Diagnostic, SourcePos, TaskFileError
from dsl.file_paths import beside_task
from dsl.model import Task
from dsl.name_suggestions import did_you_mean, listing, unknown
from dsl.sampling import periods_words, spacing_words, whole_periods
from dsl.trees import TreeNode
from learn.errors import ModelError
from learn.tree_design import replan as design_replan
from runtime.tree import Replanner, TreeRouter
from runtime.tree_sensing import Classifier
from snapfit.pose_sense import pose_sense

REPLAN_DEPTH = 6
"""The depth bound of a tree re-planned online [elements] (the designer's default is 8;
fewer keeps the online design quick, and a re-planned branch may re-plan again)."""


def observations_path(task: Task) -> Path | None:
    """The tree's observation model file, relative ones against the task file's folder."""
    if task.tree is None or task.tree.observations is None:
        return None
    return beside_task(task.tree.observations, task.pos.file if task.pos is not None else None)


def _refuse(task: Task, why: str) -> TaskFileError:
    pos = task.tree.pos if task.tree is not None else task.pos
    return TaskFileError([Diagnostic(why, pos, "tree.observations")])


@functools.lru_cache(maxsize=8)
def _load(path: Path, mtime_ns: int) -> om.ObservationModel:
    return om.load(path)  # once per process and file version: a sweep runs many seeds


def observation_model(task: Task) -> om.ObservationModel:
    """The task's observation model, checked against its tree (module docstring)."""
    path = observations_path(task)
    if path is None:
        raise _refuse(task, "the tree names no observation model: write "
                      "'tree observations \"MODEL.json\":' (assembly-run learn observation)")
    if not path.is_file():
        raise _refuse(task, f"no observation model at {path} (a relative path is taken from "
                      "the task file's folder)")
    try:
        model = _load(path, path.stat().st_mtime_ns)
    except om.ObservationModelError as e:
        raise _refuse(task, f"the observation model is unusable: {e}") from None
    assert task.tree is not None
    missing = sorted(set(task.elements) - set(model.elements))
    if missing:
        raise _refuse(task, f"the observation model {path.name} has no trials of the "
                      f"task's elements {', '.join(missing)}")
    if whole_periods(model.sample_period_s, task.robot.control_period_s) is None:
        raise _refuse(task, f"the observation model {path.name} samples its series every "
                      f"{spacing_words(model.sample_period_s)}, not "
                      f"{periods_words(task.robot.control_period_s)}: learn it from trials "
                      "at this period (assembly-run prepare)")
    problems = _unfit(task, model, path.name)
    if problems:
        raise TaskFileError(problems)
    return model


def _at(task: Task, key_path: str) -> SourcePos | None:
    """Where the name of ``key_path`` is written (a branch's label, a belief's state)."""
    source = task.source_map
    found = (source.keys.get(key_path) or source.find(key_path)) if source is not None else None
    return found or (task.tree.pos if task.tree is not None else task.pos)


def _branches(node: TreeNode, path: str) -> list[tuple[str, TreeNode, str]]:
    """(label, decision node, key path of the branch) of every branch under ``node``."""
    out = []
    for label, child in node.branches.items():
        sub = f"{path}.branches.{label}"
        out += [(label, node, sub), *_branches(child, sub)]
    return out


def _unfit(task: Task, model: om.ObservationModel, name: str) -> list[Diagnostic]:
    """Each state of the tree's initial belief the model does not name
    (:attr:`~dsl.observation_model.ObservationModel.states`), then each branch label the
    model does not give its node's element: in file order, the belief being written before
    the nodes."""
    assert task.tree is not None
    out: list[Diagnostic] = []
    known = model.states
    for state in task.tree.initial_belief:
        if state not in known:
            key_path = f"tree.initial_belief.{state}"
            pos = _at(task, key_path)
            out.append(Diagnostic(
                unknown("state", state, known, f"the states {name} names (its trials' "
                        "starts and ends, and the goal)"), pos, key_path,
                source_line=source_line(pos),
                hint="the tree's belief follows the model's transitions; the mass of a state "
                     "it does not name is dropped"))
    for label, node, key_path in _branches(task.tree.root, "tree.root"):
        element = model.elements.get(node.element or "")
        if element is not None and label not in element.labels:
            pos = _at(task, key_path)
            out.append(Diagnostic(
                f"unknown label '{label}' of {node.element}{did_you_mean(label, element.labels)}"
                f"; {node.element}'s labels in {name} are {listing(element.labels)}", pos,
                key_path, source_line=source_line(pos),
                hint="a branch's label is a cluster the observation model gives the element "
                     "(assembly-run design writes the tree with them): the classifier never "
                     "says another, so that branch is never taken"))
    return out


def model_classifier(model: om.ObservationModel) -> Classifier:
    """``dsl.observation_model.classify`` on ``model``."""
    def classify(element: str, series: Mapping[str, np.ndarray]) -> str:
        return om.classify(model, element, {k: np.asarray(v, dtype=float)
                                            for k, v in series.items()})
    return classify


def declared_only(model: om.ObservationModel, task: Task) -> om.ObservationModel:
    """``model`` with only the elements ``task`` declares: what the runtime can run. A tree
    needs only its own elements declared, and a re-plan from the whole model chose one the
    task has no state for (an internal error, 'unknown state tree:Left')."""
    return model.model_copy(update={"elements": {
        name: e for name, e in model.elements.items() if name in task.elements}})


def model_replanner(model: om.ObservationModel, depth: int = REPLAN_DEPTH) -> Replanner:
    """The designer, online: a subtree from the router's belief (None when it cannot)."""
    def replan(belief: Mapping[str, float], _records: list[dict[str, Any]],
               avoid: frozenset[str]) -> TreeNode | None:
        try:
            return TreeNode.model_validate(design_replan(model, dict(belief), depth,
                                                         avoid=avoid))
        except (om.ObservationModelError, ModelError):
            return None  # nothing to plan from (every state a dead end): the run fails
    return replan


def tree_router(task: Task, seed: int, misclassify: float = 0.0,
                classifier: Classifier | None = None, replan: bool = True) -> TreeRouter | None:
    """A fresh router for one run of ``task`` (None for a task without a tree).
    ``replan``: re-plan online on an unplanned or likely wrong label (``--no-replan``
    turns it off, for comparison)."""
    if task.tree is None:
        return None
    if classifier is not None:
        return TreeRouter(task, classifier, misclassify=misclassify, seed=seed)
    model = observation_model(task)
    return TreeRouter(task, model_classifier(model),
                      replan=model_replanner(declared_only(model, task)) if replan else None,
                      observations=model, pose=pose_sense(task), misclassify=misclassify,
                      seed=seed)


def tree_options_note(task: Task, misclassify: float, replan: bool) -> str | None:
    """A note when ``--misclassify`` or ``--no-replan`` is given for a task without a tree,
    where neither changes anything; None otherwise."""
    given = [flag for flag, on in (("--misclassify", misclassify > 0.0),
                                   ("--no-replan", not replan)) if on]
    if task.tree is None and given:
        return (f"note: {' and '.join(given)} {'is' if len(given) == 1 else 'are'} for a "
                f"task with a tree; '{task.task}' has none, so "
                f"{'it changes' if len(given) == 1 else 'they change'} nothing")
    return None


__all__ = ["REPLAN_DEPTH", "declared_only", "model_classifier", "model_replanner",
           "observation_model", "observations_path", "tree_options_note", "tree_router"]
