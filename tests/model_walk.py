"""Walk a task model: every node, for tests that check a property of all of them."""

from __future__ import annotations

from pydantic import BaseModel


def model_nodes(obj: object) -> list[BaseModel]:
    """Every pydantic node reachable from ``obj`` (itself included), depth first."""
    found: list[BaseModel] = []
    if isinstance(obj, BaseModel):
        found.append(obj)
        for name in type(obj).model_fields:
            found += model_nodes(getattr(obj, name))
    elif isinstance(obj, dict):
        for v in obj.values():
            found += model_nodes(v)
    elif isinstance(obj, tuple | list):
        for v in obj:
            found += model_nodes(v)
    return found
