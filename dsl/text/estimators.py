"""The ``estimator`` line of ``.task`` files (``dsl.estimators``), read and written.

::

    estimator grasp on z_u: process_noise 1 um, measurement_noise 2 mm/s, initial_std 3 mm, in s1

(optionally ``initial 0 mm`` too). ``in`` lists the states where the filter updates. Key
paths are the YAML ones (``estimators.grasp.process_noise``), so errors point at the same
words in both syntaxes.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from lark import Token, Tree

from dsl.estimators import Estimator
from dsl.fields import keyed, required
from dsl.text.reader import Builder, Skip, subtrees, tokens
from dsl.units import Dims

# word -> (model field, its Q), from the model's field table, in the order the writer writes.
_QUANTITIES = keyed(Estimator)
_REQUIRED = (*(w for w, (f, _) in _QUANTITIES.items() if required(Estimator, f)), "in")


def read_estimator(b: Builder, tree: Tree[Token], path: str) -> Estimator:
    """``estimator NAME on COORD: word qty, ..., in STATE...`` -> :class:`Estimator`."""
    coord = tree.children[1]
    assert isinstance(coord, Token)
    b.mark(f"{path}.coordinate", coord, anchor=False)
    fields: dict[str, Any] = {"coordinate": str(coord)}
    seen: dict[str, Any] = {}
    failed = False
    for item in subtrees(tree):
        try:
            if item.data == "estimator_states":
                b.once(seen, "in", item, "'in'", f"{path}.states")
                b.mark(f"{path}.states", item, anchor=False)
                fields["states"] = tuple(str(t) for t in tokens(item))
                for i, tok in enumerate(tokens(item)):  # as YAML records a list's entries
                    b.mark_value(f"{path}.states[{i}]", tok)
                continue
            word = str(item.children[0])
            field, q = _QUANTITIES[word]
            sub = f"{path}.{word}"
            b.once(seen, word, item, f"'{word}'", sub)
            b.mark(sub, item.children[1], anchor=False)
            fields[field] = b.field_value(item.children[1], sub, q)
        except Skip:
            failed = True
    missing = [w for w in _REQUIRED if w not in seen]
    for w in missing:
        b.fail(tree, f"missing '{w}' in estimator '{tree.children[0]}': write "
               "process_noise, measurement_noise, initial_std and 'in STATE...'", f"{path}.{w}")
    if failed or missing:
        raise Skip(path)
    names = {f: w for w, (f, _) in _QUANTITIES.items()} | {"states": "states"}
    out: Estimator = b.build(Estimator, fields, tree, path, names)
    return out


def estimator_lines(estimators: dict[str, Estimator],
                    q: Callable[[str, float, Dims], str],
                    add: Callable[..., None]) -> None:
    """Write each estimator as one line; ``q(path, value, dims)`` spells a quantity."""
    for name, est in estimators.items():
        path = f"estimators.{name}"
        parts = [f"{word} {q(f'{path}.{word}', getattr(est, field), fq.dims)}"
                 for word, (field, fq) in _QUANTITIES.items() if fq.dims is not None]
        parts.append("in " + " ".join(est.states))
        add(f"estimator {name} on {est.coordinate}: " + ", ".join(parts), 0, (path,), True)


__all__ = ["estimator_lines", "read_estimator"]
