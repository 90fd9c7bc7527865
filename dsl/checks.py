"""Static checks of a built task: names, 6-DOF accounting, units, the state machine.

:func:`check_task` returns every diagnostic, errors and warnings alike; ``dsl.load``
raises the errors and hands back the warnings. Warnings (the task can run, but likely not
as meant): an unreachable state; a ZYX ``theta`` that can reach +-90 deg (under force or
compliant control, under velocity control without a timeout or with one long enough, or a
position setpoint within 15 deg of it: ``dsl.theta_checks``); a force setpoint above the
robot's limit (``dsl.safety_limit_checks``); an uncertainty coordinate without a declared
distribution.

Diagnostics carry a key path (``states.approach.until[0]``); where a model node has no
position for it, the loader finds it through the front end's source map.
"""

from __future__ import annotations

import dataclasses
import re
from collections import Counter
from collections.abc import Mapping

from dsl import model as m
from dsl.chains import RotateZYX, Translate
from dsl.control_modes import HoldMode, PositionMode
from dsl.cycle_checks import cycle_diagnostics
from dsl.dimension_rules import TypeProblem
from dsl.element_checks import element_diagnostics
from dsl.errors import Diagnostic, Problem, SourcePos
from dsl.estimator_checks import estimator_diagnostics
from dsl.exit_checks import dead_exit_diagnostics, unreachable_diagnostics
from dsl.expression_tree import Call, Expr
from dsl.free_outputs import free_output_diagnostics, unknown_constrained
from dsl.limits import MAX_NAME_LENGTH, MAX_STATES, MAX_SUGGESTIONS, exceeded
from dsl.name_suggestions import suggestion, unknown
from dsl.quantity_schema import NAME
from dsl.robots import FLANGE_ROLE
from dsl.safety_limit_checks import force_limit_diagnostics, sensor_range_diagnostics
from dsl.setpoint_checks import setpoint_diagnostics
from dsl.signal_typing import (
    Context,
    check_condition,
    constraint_dims,
    output_dims,
    output_expr_dims,
    signal_dims,
)
from dsl.stored import store_diagnostics
from dsl.theta_checks import theta_diagnostics
from dsl.trees import TREE_STATE
from dsl.units import Quantity
from dsl.yaml.reader import dims_problem


class _Found:
    def __init__(self) -> None:
        self.diags: list[Diagnostic] = []
        self.incomplete_chain = False
        """A chain lacks coordinates: the names it lacks are not reported again elsewhere."""

    def error(self, message: str | Problem, key_path: str, pos: SourcePos | None = None,
              hint: str = "") -> None:
        self.diags.append(Problem.of(message).at(pos, key_path, hint))

    def warn(self, message: str, key_path: str, pos: SourcePos | None = None,
             hint: str = "") -> None:
        self.diags.append(Diagnostic(message, pos, key_path=key_path, severity="warning",
                                     hint=hint))

    def problem(self, p: TypeProblem, key_path: str) -> None:
        self.diags.append(p.diagnostic(key_path))


# --- chains and outputs --------------------------------------------------------------------


def _check_chains(task: m.Task, f: _Found) -> None:
    frames = list(task.frames)
    owners: dict[str, list[str]] = {}
    for cname, chain in task.chains.items():
        base = f"chains.{cname}"
        for key, source in (("o1", "scene"), ("o2", "robot")):
            ref = getattr(chain, key)
            if ref not in task.frames:
                f.error(unknown("frame", ref, frames, "frames"), f"{base}.{key}")
            elif task.frames[ref].source != source:
                # The loop closes from the work object (a scene frame) to the robot.
                f.error(f"{key} '{ref}' must be a {source} frame; it is a "
                        f"{task.frames[ref].source} frame", f"{base}.{key}")
        robot_sites = tuple(s for s in (task.robot.flange, task.robot.ft_sensor) if s)
        if chain.o2 in task.frames and task.frames[chain.o2].source == "robot" \
                and task.frames[chain.o2].ref not in (*robot_sites, FLANGE_ROLE):
            # Not a site the robot section names: say so, before what o2 must be.
            named = " and ".join(f"'{s}' (robot.{k})" for k, s in
                                 (("flange", task.robot.flange),
                                  ("ft_sensor", task.robot.ft_sensor)) if s)
            f.error(f"the robot has no site '{task.frames[chain.o2].ref}'; its sites are "
                    f"{named}", f"frames.{chain.o2}",
                    hint=f"a chain ends at the flange: write 'robot {FLANGE_ROLE}'")
        elif chain.o2 in task.frames and task.frames[chain.o2].source == "robot" \
                and task.frames[chain.o2].ref not in (task.robot.flange, FLANGE_ROLE):
            f.error(f"o2 '{chain.o2}' must be the robot's flange '{task.robot.flange}' (the "
                    f"site the Jacobian is taken at); it is '{task.frames[chain.o2].ref}'",
                    f"{base}.o2")
        for key in ("f1", "f2"):
            ref = getattr(chain, key)
            if ref in task.frames:
                f.error(f"feature frame '{ref}' has the name of an object frame; feature "
                        f"frames f1 and f2 are new frames of the chain", f"{base}.{key}")
        feature = chain.feature_coords()
        if len(feature) != 6:
            more = "add" if len(feature) < 6 else "remove"
            f.error(f"chain '{cname}' has {len(feature)} feature coordinates "
                    f"({', '.join(feature) or 'none'}); a chain o1 -> f1 -> f2 -> o2 closes "
                    f"6 degrees of freedom: {more} {abs(6 - len(feature))}", base)
            f.incomplete_chain = True
        for link in ("o1_f1", "f1_f2", "f2_o2"):
            axes: Counter[str] = Counter()
            for i, t in enumerate(getattr(chain, link)):
                if isinstance(t, Translate):
                    axes.update(a.axis for a in t.axes)
                    for a in t.axes:
                        owners.setdefault(a.coord, []).append(f"{base}.{link}[{i}]")
                elif isinstance(t, RotateZYX):
                    for c in t.coords:
                        owners.setdefault(c, []).append(f"{base}.{link}[{i}]")
            for axis, n in axes.items():
                if n > 1:
                    f.error(f"link {link} of chain '{cname}' translates along {axis} {n} "
                            f"times; each axis at most once per link", f"{base}.{link}")
        for coord in chain.uncertainty_coords():
            if coord not in task.scene.uncertainties:
                # At the transform that declares it (owners has it by now), with the scene's
                # uncertainty it may be a typo of.
                f.warn(f"uncertainty coordinate '{coord}' has no distribution in "
                       f"scene.uncertainties; it is taken as 0", owners[coord][0],
                       hint=suggestion(coord, list(task.scene.uncertainties)))
    for coord, where in owners.items():
        if len(where) > 1:
            f.error(f"coordinate '{coord}' is declared {len(where)} times ({', '.join(where)}); "
                    "coordinate names are unique in a task", where[-1])


def _check_robot(task: m.Task, f: _Found) -> None:
    home = task.robot.home_q_rad
    if home is not None and task.robot.joints and len(home) != len(task.robot.joints):
        f.error(f"home gives {len(home)} joint angles for {len(task.robot.joints)} joints",
                "robot.home")


def _check_outputs(task: m.Task, f: _Found) -> None:
    for name, out in task.outputs.items():
        try:
            output_expr_dims(out.expr, task)
        except TypeProblem as p:
            f.problem(p, f"outputs.{name}")


# --- states --------------------------------------------------------------------------------


def setpoint_units(task: m.Task, quantities: Mapping[str, tuple[Quantity, SourcePos]]
                   ) -> list[Diagnostic]:
    """Check the written units of setpoints, gains and stiffnesses against their outputs.

    ``quantities`` maps key paths (``states.s.constraints.z.position``) to the quantity as
    written; only a text front end has them, a task built in code is SI by construction.
    """
    f = _Found()
    dims = output_dims(task)
    for path, (q, pos) in quantities.items():
        parts = path.split(".")
        # An element's step (elements.<element>.step) is a travel along its output.
        if len(parts) == 3 and parts[0] == "elements" and parts[2] == "step":
            el = task.elements.get(parts[1])
            if el is not None and el.step.output in dims and q.dims != dims[el.step.output]:
                f.error(dims_problem(f"the step along '{el.step.output}'", q,
                                     dims[el.step.output]), path, pos)
            continue
        # states.<state>.constraints.<output>.<mode>[.<field>], or elements.<element>...
        if len(parts) < 5 or parts[0] not in ("states", "elements") or parts[2] != "constraints":
            continue
        state, out, mode = parts[1], parts[3], parts[4]
        field = parts[5] if len(parts) > 5 else mode
        owner = task.states if parts[0] == "states" else task.elements
        constraint = owner[state].constraints.get(out)
        if out not in dims or constraint is None:
            continue  # an unknown output is reported on its own
        mode_name = constraint.mode
        want = constraint_dims(mode_name, field, dims[out])
        what = {"gain": "gain", "stiffness": "stiffness"}.get(field, f"{mode_name} setpoint")
        if want is None:
            f.error(f"{mode_name} control needs a length or angle output; '{out}' is neither",
                    path, pos)
        elif q.dims != want:
            f.error(dims_problem(f"the {what} of '{out}'", q, want), path, pos)
    return f.diags


def _names(task: m.Task) -> list[tuple[str, str]]:
    """Every name the task file gives, with the key path where it is written."""
    named: list[tuple[str, str]] = [(task.task, "task")]
    named += [(j, "robot.joints") for j in task.robot.joints]
    named += [(k, f"scene.params.{k}") for k in task.scene.params]
    named += [(k, f"scene.uncertainties.{k}") for k in task.scene.uncertainties]
    named += [(k, f"frames.{k}") for k in task.frames]
    for cname, chain in task.chains.items():
        base = f"chains.{cname}"
        named += [(cname, base), (chain.f1, f"{base}.f1"), (chain.f2, f"{base}.f2")]
        named += [(c, base) for c in (*chain.feature_coords(), *chain.uncertainty_coords())]
    named += [(k, f"outputs.{k}") for k in task.outputs]
    named += [(k, f"final.{k}") for k in task.final]
    named += [(k, f"states.{k}") for k in task.states]
    named += [(k, f"elements.{k}") for k in task.elements]
    return named


_IDENTIFIER = re.compile(NAME)
# The sections of _names whose names conditions and targets read: the kind of each.
_NAMED_IN_CONDITIONS = {"final": "state", "states": "state", "outputs": "output",
                        "elements": "element"}


def _check_sizes(task: m.Task, f: _Found) -> None:
    """The limits of dsl.limits that only the built task shows (states, name lengths), and
    the names that conditions and targets read."""
    if len(task.states) > MAX_STATES:
        extra = list(task.states)[MAX_STATES]
        f.error(exceeded("the task has", len(task.states), MAX_STATES, "states")
                + f" (MAX_STATES); state '{extra}' is past the limit", f"states.{extra}")
    for name, key_path in _names(task):
        if len(name) > MAX_NAME_LENGTH:
            f.error(exceeded(f"the name '{name[:20]}...' has", len(name), MAX_NAME_LENGTH,
                             "characters") + " (MAX_NAME_LENGTH)", key_path)
        # A state, output or element is named in conditions and targets, which read a
        # name as letters, digits and '_': YAML let 'my state' through, and fmt --to task
        # then wrote a file that did not parse.
        kind = _NAMED_IN_CONDITIONS.get(key_path.split(".", 1)[0])
        if kind is not None and not _IDENTIFIER.fullmatch(name):
            f.error(f"the {kind} name {name!r} is not a name: letters, digits and '_', "
                    f"not starting with a digit", key_path)


def _check_targets(task: m.Task, f: _Found) -> None:
    names = [*task.states, *task.final]
    if task.tree is not None:
        names.append(TREE_STATE)  # the tree is entered like a state (dsl.trees)
    known = set(names)
    plural = "states"
    # Finding the closest of n names costs O(n): suggest for the first few unknown ones only.
    suggested = 0
    # One unknown name is one mistake: said at its first use, its other uses counted (a
    # final state left out of 'final' was 20 identical errors).
    uses: Counter[str] = Counter()
    first_error: dict[str, int] = {}  # name -> index of its error in f.diags

    def target(name: str, key_path: str, pos: SourcePos | None = None) -> None:
        nonlocal suggested
        if name not in known:
            uses[name] += 1
            if uses[name] > 1:
                return
            suggested += 1
            first_error[name] = len(f.diags)
            # '-> tree' enters a tree section; without one it is no state at all.
            no_tree = (f"'{TREE_STATE}' enters the task's tree section, and this task has "
                       f"none: add one (a 'tree' block, or t.tree(...) in code)"
                       if name == TREE_STATE else "")
            f.error(unknown("state", name, names, plural, suggest=suggested <= MAX_SUGGESTIONS),
                    key_path, pos, hint=no_tree)

    if task.initial in task.final:
        f.error(f"the initial state '{task.initial}' is a final state", "initial")
    else:
        target(task.initial, "initial")
    for name in task.final:
        if name in task.states:
            f.error(f"final state '{name}' is also defined in states; a final state has no "
                    "constraints and no exits", f"states.{name}")
    for sname, state in task.states.items():
        base = f"states.{sname}"
        for i, tr in enumerate(state.transitions):
            target(tr.target, f"{base}.until[{i}]", tr.pos)
        if state.timeout is not None:
            target(state.timeout.target, f"{base}.timeout", state.timeout.pos)
        if state.on_failure is not None:
            target(state.on_failure, f"{base}.on_failure")
        if state.fail_if and state.on_failure is None:
            f.error(f"state '{sname}' has fail_if but no on_failure: name the state to go to",
                    f"{base}.fail_if")
        if not state.transitions and state.timeout is None:
            f.error(f"state '{sname}' has no exit: give it 'until' transitions or a timeout",
                    base)
    for named, i in first_error.items():
        more = uses[named] - 1
        if more:
            f.diags[i] = dataclasses.replace(f.diags[i], hint=(
                f"{more} other exit{'s' * (more > 1)} name{'s' * (more == 1)} '{named}' too "
                f"(not repeated): fix the name, or declare '{named}' as a state or under "
                f"final"))


def _check_state_signals(task: m.Task, f: _Found) -> None:
    signals, outs = signal_dims(task), output_dims(task)
    for sname, state in task.states.items():
        base = f"states.{sname}"
        f.diags.extend(unknown_constrained(task, state, "state", sname))

        def hook(call: Call, out: str, state: m.State = state, sname: str = sname) -> None:
            if call.fn != "error":
                return
            mode = state.constraints.get(out)
            if not isinstance(mode, PositionMode | HoldMode):
                how = f"under {mode.mode} control" if mode is not None else "free"
                raise TypeProblem(f"error({out}) needs '{out}' under position or hold control "
                                  f"in state '{sname}'; it is {how} there", call.pos)

        ctx = Context(signals, outs, hook, params=tuple(task.params))
        conds: list[tuple[Expr, str]] = [
            (tr.condition, f"{base}.until[{i}]") for i, tr in enumerate(state.transitions)]
        conds += [(c, f"{base}.fail_if[{i}]") for i, c in enumerate(state.fail_if)]
        for cond, key_path in conds:
            try:
                check_condition(cond, ctx)
            except TypeProblem as p:
                f.problem(p, key_path)


def _check_reachable(task: m.Task, f: _Found) -> None:
    if task.initial not in task.states:
        return
    seen = {task.initial}
    todo = [task.initial]
    while todo:
        here = todo.pop()
        if here == TREE_STATE and task.tree is not None:
            # The tree's leaves end the run in the first final state of their kind.
            leaves = {n.result for _, n in task.tree.root.walk() if n.result is not None}
            for kind in leaves:
                first = next((k for k, v in task.final.items() if v == kind), None)
                if first is not None and first not in seen:
                    seen.add(first)
        state = task.states.get(here)
        if state is None:
            continue
        nxt = [t.target for t in state.transitions]
        nxt += [state.timeout.target] if state.timeout is not None else []
        nxt += [state.on_failure] if state.on_failure is not None else []
        for name in nxt:
            if name not in seen:
                seen.add(name)
                todo.append(name)
    f.diags.extend(unreachable_diagnostics(task, seen))


def check_task(task: m.Task) -> list[Diagnostic]:
    """Every static problem of ``task``, errors then warnings in the order found."""
    f = _Found()
    _check_sizes(task, f)
    _check_robot(task, f)
    _check_chains(task, f)
    _check_outputs(task, f)
    _check_targets(task, f)
    _check_state_signals(task, f)
    f.diags.extend(setpoint_diagnostics(task))
    f.diags.extend(free_output_diagnostics(task))
    f.diags.extend(cycle_diagnostics(task))
    f.diags.extend(dead_exit_diagnostics(task))
    f.diags.extend(store_diagnostics(task))
    _check_reachable(task, f)
    f.diags.extend(theta_diagnostics(task))
    f.diags.extend(force_limit_diagnostics(task))
    f.diags.extend(estimator_diagnostics(task))
    f.diags.extend(element_diagnostics(task))
    f.diags.extend(sensor_range_diagnostics(task))
    if f.incomplete_chain:
        # Every use of a coordinate the chain lacks would repeat the chain's one error.
        kept = [d for d in f.diags if not _knock_on(d)]
        left_out = len(f.diags) - len(kept)
        if left_out:
            first = next(i for i, d in enumerate(kept) if d.message.startswith("chain '"))
            kept[first] = dataclasses.replace(kept[first], hint=(
                f"{left_out} more errors about names the chain lacks are left out; the "
                f"outputs and conditions are checked once the chain is whole"))
        return kept
    return f.diags


_KNOCK_ON = ("unknown coordinate ", "unknown output ", "unknown signal or parameter ",
             "unknown signal ")


def _knock_on(d: Diagnostic) -> bool:
    """An unknown-name error in the outputs or the states: what a short chain causes."""
    where = d.key_path or ""
    return (d.severity == "error" and where.startswith(("outputs", "states", "estimators"))
            and d.message.startswith(_KNOCK_ON))


__all__ = ["check_task", "setpoint_units"]
