"""Static checks of the ``estimators`` section (``dsl.estimators``), run by ``dsl.checks``.

The model itself refuses noise levels and stds that are not positive and finite (with
the file position); here are the checks that need the rest of the task: the coordinate is
an uncertainty coordinate of a chain, translated in that chain's ``f2_o2`` link, which does
not rotate (the measurement model of ``runtime.estimator`` needs both); each coordinate
has one estimator; the states exist (their unknown names capped as every list of names)
and are not final.
"""

from __future__ import annotations

from dsl import model as m
from dsl.chains import Chain, Fixed, RotateZYX, Translate
from dsl.errors import Diagnostic
from dsl.name_suggestions import closest, suggestion, unknown_in_list


def _link_problem(chain: Chain, coord: str) -> str:
    """Why the chain's f2_o2 link does not fit the measurement model, or ''."""
    translated = False
    for t in chain.f2_o2:
        if isinstance(t, RotateZYX) or (isinstance(t, Fixed) and any(t.rpy_rad)):
            return "its chain's f2_o2 link rotates"
        if isinstance(t, Translate):
            translated |= any(a.coord == coord for a in t.axes)
    return "" if translated else "it is not a translation of the chain's f2_o2 link"


def _chain_typo_hint(task: m.Task, coord: str, uncertain: dict[str, Chain]) -> str:
    """When ``coord`` is a scene uncertainty and a chain's uncertainty coordinate has no
    distribution (``translate z=-z_v`` for ``z_u``), the typo is likelier in the chain than
    in the estimator: say where to mend it; else ''."""
    if coord not in task.scene.uncertainties:
        return ""
    orphans = [c for c in uncertain if c not in task.scene.uncertainties]
    if not orphans:
        return ""
    orphan = closest(coord, orphans) or orphans[0]
    chain = next(n for n, ch in task.chains.items() if ch is uncertain[orphan])
    return (f"'{coord}' is a scene uncertainty, but chain '{chain}' names its uncertainty "
            f"coordinate '{orphan}', which the scene does not declare: if that is a typo "
            f"of '{coord}', mend it in the chain")


def estimator_diagnostics(task: m.Task) -> list[Diagnostic]:
    """Every problem of ``task.estimators`` that needs the chains and states to see."""
    out: list[Diagnostic] = []
    uncertain = {c: ch for ch in task.chains.values() for c in ch.uncertainty_coords()}
    states = [s for s in task.states if s not in task.final]
    owner: dict[str, str] = {}
    for name, est in task.estimators.items():
        path = f"estimators.{name}"
        coord = est.coordinate
        if coord not in uncertain:
            known = ", ".join(sorted(uncertain)) or "none"
            out.append(Diagnostic(
                f"estimator '{name}': '{coord}' is not an uncertainty coordinate of a chain "
                f"(they are: {known})", None, key_path=f"{path}.coordinate",
                hint=_chain_typo_hint(task, coord, uncertain) or
                suggestion(coord, list(uncertain))))
        else:
            problem = _link_problem(uncertain[coord], coord)
            if problem:
                out.append(Diagnostic(
                    f"estimator '{name}': {problem}; the estimate comes from the flange "
                    "turning about the tool tip f2, so the coordinate must translate the "
                    "flange from f2 along an f2 axis", None, key_path=f"{path}.coordinate"))
            if coord in owner:
                out.append(Diagnostic(
                    f"estimator '{name}': '{coord}' is estimated by '{owner[coord]}' already",
                    None, key_path=f"{path}.coordinate"))
            owner.setdefault(coord, name)
        unknown: list[tuple[str, str]] = []
        for i, st in enumerate(est.states):
            if st in task.final:
                out.append(Diagnostic(
                    f"estimator '{name}': '{st}' is a final state; an estimator runs in "
                    "states the machine stays in", None, key_path=f"{path}.states[{i}]",
                    hint=suggestion(st, states)))
            elif st not in states:
                unknown.append((st, f"{path}.states[{i}]"))
        out += unknown_in_list(unknown, states, "state", "states",
                               f"the states of estimator '{name}'",
                               "an estimator runs in states the machine stays in")
    return out


__all__ = ["estimator_diagnostics"]
