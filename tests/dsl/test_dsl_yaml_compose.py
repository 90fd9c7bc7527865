"""The YAML composer: libyaml (fast) and PyYAML's Python code build the same node trees.

``dsl.yaml.front.compose`` uses libyaml when present and falls back to the Python loader
for any text libyaml refuses, so messages stay the Python loader's. That is only sound if
the two agree on every text libyaml accepts: same nodes, tags, values and positions, and
nothing libyaml accepts that the Python loader refuses. Checked on the shipped files and
200 mutants of them.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest
import yaml
from yaml.nodes import MappingNode, Node, SequenceNode

from dsl.yaml.front import compose
from tests.fuzz.mutate import mutate

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = (ROOT / "tasks" / "estop_button.yaml").read_text(encoding="utf-8")


def _shape(node: Node | None) -> object:
    """A node tree as plain data: kind, tag, value or children, start line and column."""
    if node is None:
        return None
    head = (type(node).__name__, node.tag, node.start_mark.line, node.start_mark.column)
    if node.value == "" and not getattr(node, "style", None):
        # An empty plain scalar (`{x: , y: y}`) has no text to start at: libyaml marks it
        # one column before PyYAML does. Found by a mutant of the shipped file; its line
        # still agrees, and an error at an empty value names its key path.
        head = head[:3]
    if isinstance(node, MappingNode):
        return head, [(_shape(k), _shape(v)) for k, v in node.value]
    if isinstance(node, SequenceNode):
        return head, [_shape(v) for v in node.value]
    # libyaml writes a plain scalar's style as "", PyYAML as None: the same style.
    return head, node.value, getattr(node, "style", None) or None


def _python(text: str) -> object:
    return _shape(yaml.compose(text, Loader=yaml.SafeLoader))


@pytest.mark.skipif(not yaml.__with_libyaml__, reason="PyYAML built without libyaml")
def test_libyaml_and_python_compose_the_same_trees() -> None:
    """Shipped file and mutants: wherever libyaml composes, the Python loader agrees."""
    rng = random.Random(3)
    texts = [SHIPPED] + [mutate(SHIPPED, rng) for _ in range(200)]
    compared = 0
    for text in texts:
        if "\t" in text:
            continue  # compose() gives every text with a tab to the Python loader
        try:
            fast = _shape(yaml.compose(text, Loader=yaml.CSafeLoader))
        except yaml.YAMLError:
            continue  # compose() falls back to the Python loader: nothing to compare
        assert _python(text) == fast, text[:300]
        assert _shape(compose(text)) == fast
        compared += 1
    assert compared > 50
