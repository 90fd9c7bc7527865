"""explain --graph: every edge label whole (wrapped, never cut), fail_if with its conditions."""

from __future__ import annotations

from pathlib import Path

import dsl
from snapfit.graph import _label, _merged, state_graph

ROOT = Path(__file__).resolve().parents[2]


def test_labels_are_whole_and_fail_if_edges_show_their_condition() -> None:
    """The shipped task's long 'until' of approach and y_search's fail_if appear in full in
    the picture's labels (line breaks aside); no label is cut with an ellipsis."""
    task = dsl.load(ROOT / "tasks" / "estop_button.task")
    merged = _merged(state_graph(task))
    labels = {pair: _label(edges).replace("\n", " ") for pair, edges in merged.items()}
    assert labels[("approach", "fast_z_search")] == \
        task.states["approach"].transitions[0].condition.to_text()
    assert "fail_if travel(y) < -32 mm" in labels[("y_search", "failed")]
    assert "after 4 s" in labels[("y_search", "failed")]
    assert not any("…" in text for text in labels.values())
    assert all(len(line) <= 34 for e in merged.values() for line in _label(e).split("\n")
               if " " in line)
