"""explain --graph on a task with a tree: the state graph has the 'tree' state its states
enter (it crashed with KeyError 'tree', exit 3), and the tree is drawn beside it."""

from __future__ import annotations

from pathlib import Path

import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from PIL import Image

import dsl
from dsl.trees import TaskTree, TreeNode
from snapfit.cli import main
from snapfit.graph import state_graph
from snapfit.tree_graph import _count, tree_figure, tree_path

ROOT = Path(__file__).resolve().parents[2]
PEG_TREE = ROOT / "tasks" / "peg_in_hole.task"


def test_the_state_graph_has_the_tree_state() -> None:
    """The tree is a state of the graph, with an edge to the final state each kind of its
    leaves ends the run in (it was drawn with no edge out, and 'done' unconnected)."""
    graph = state_graph(dsl.load(PEG_TREE))
    names = {n.name for n in graph.nodes}
    assert "tree" in names and all(e.target in names for e in graph.edges)
    out = [(e.target, e.kind, e.label) for e in graph.edges if e.source == "tree"]
    assert out == [("done", "transition", "a success leaf"),
                   ("failed", "failure",
                    "a failure leaf no re-plan goes on from, or an element over 5 s")]


def test_explain_graph_draws_the_tree_and_never_overwrites(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    picture = tmp_path / "g.png"
    assert main(["explain", str(PEG_TREE), "--graph", str(picture)]) == 0
    drawn = tree_path(picture)
    assert drawn == tmp_path / "g_tree.png"
    with Image.open(drawn) as im:
        assert im.format == "PNG" and im.size[1] > im.size[0]  # a tall tree, root left
    assert str(drawn) in capsys.readouterr().err
    picture.unlink()
    picture.with_suffix(".mmd").unlink()
    assert main(["explain", str(PEG_TREE), "--graph", str(picture)]) == 2  # g_tree.png exists
    assert (f"it also writes {tmp_path / 'g_tree.png'} (the task sequence tree's picture), "
            f"which exists; nothing is ever overwritten") in capsys.readouterr().err


def test_a_subtree_below_the_bound_is_counted_not_drawn() -> None:
    leaf = TreeNode(result="success")
    node = TreeNode(element="Down", branches={"a": leaf, "b": TreeNode(
        element="Left", branches={"c": leaf, "d": TreeNode(result="failure")})})
    assert _count(node) == (2, 3)
    TaskTree(root=node)  # a valid tree section


@pytest.mark.parametrize("max_depth", [1, 4])
def test_the_title_clears_every_box(max_depth: int) -> None:
    """The title sits in the band above the first row: on the shipped tree (64 in tall at
    depth 4) matplotlib's default placement put it among the first column's leaves."""
    tree = dsl.load(PEG_TREE).tree
    assert tree is not None
    fig = tree_figure(tree, "task 'peg_in_hole': its task sequence tree", max_depth)
    renderer = FigureCanvasAgg(fig).get_renderer()
    title = fig.texts[0].get_window_extent(renderer)
    boxes = [p.get_window_extent(renderer) for p in fig.axes[0].patches]
    assert boxes and not any(title.overlaps(b) for b in boxes)


def test_tree_depth_sets_how_deep_the_picture_goes(tmp_path: Path) -> None:
    """``--tree-depth 2``: fewer rows than the default depth's picture, as wide or less."""
    sizes = []
    for depth in ([], ["--tree-depth", "2"]):
        picture = tmp_path / f"g{len(depth)}.png"
        assert main(["explain", str(PEG_TREE), "--graph", str(picture), *depth]) == 0
        with Image.open(tree_path(picture)) as im:
            sizes.append(im.size)
    (w_default, h_default), (w_two, h_two) = sizes
    assert h_two < h_default / 2 and w_two < w_default


@pytest.mark.parametrize(("argv", "said"), [
    (["--tree-depth", "2"], "--tree-depth needs --graph PATH"),
    (["--graph", "G.png", "--tree-depth", "0"], "--tree-depth is a whole number >= 1, not '0'"),
])
def test_tree_depth_refused_where_it_would_draw_nothing(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str],
        said: str) -> None:
    argv = [str(tmp_path / a) if a == "G.png" else a for a in argv]
    try:
        code = main(["explain", str(PEG_TREE), *argv])
    except SystemExit as e:  # argparse's own refusal of the value
        code = e.code
    assert code == 2
    assert said in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_tree_depth_of_a_task_without_a_tree_is_refused_and_nothing_drawn(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    picture = tmp_path / "g.png"
    estop = ROOT / "tasks" / "estop_button.task"
    assert main(["explain", str(estop), "--graph", str(picture), "--tree-depth", "2"]) == 2
    assert "has no tree section" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []
