"""Static checks of the ``estimators`` section (``dsl.estimators``), run by ``dsl.checks``.

The model itself refuses noise levels and stds that are not positive and finite (with
the file position); here are the checks that need the rest of the task: the coordinate is
an uncertainty coordinate of a chain, translated in that chain's ``f2_o2`` link, which does
not rotate (the measurement model of ``runtime.estimator`` needs both); each coordinate
has one estimator; the states exist and are not final.
"""

from __future__ import annotations

from dsl import model as m
from dsl.chains import Chain, Fixed, RotateZYX, Translate
from dsl.errors import Diagnostic
from dsl.name_suggestions import suggestion


def _link_problem(chain: Chain, coord: str) -> str:
    """Why the chain's f2_o2 link does not fit the measurement model, or ''."""
    translated = False
    for t in chain.f2_o2:
        if isinstance(t, RotateZYX) or (isinstance(t, Fixed) and any(t.rpy_rad)):
            return "its chain's f2_o2 link rotates"
        if isinstance(t, Translate):
            translated |= any(a.coord == coord for a in t.axes)
    return "" if translated else "it is not a translation of the chain's f2_o2 link"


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
                hint=suggestion(coord, list(uncertain))))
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
        for st in est.states:
            if st not in states:
                what = "a final state" if st in task.final else "not a state"
                out.append(Diagnostic(
                    f"estimator '{name}': '{st}' is {what}; an estimator runs in states "
                    "the machine stays in", None, key_path=f"{path}.states",
                    hint=suggestion(st, states)))
    return out


__all__ = ["estimator_diagnostics"]
