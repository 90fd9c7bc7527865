"""The API's warnings reach the user: ``build()`` shows each one through Python's warnings
(issue 9: they sat in ``t.warnings`` and were never shown)."""

from __future__ import annotations

import warnings

import pytest

from dsl.errors import TaskWarning
from snapfit.api import s, time_in_state
from tests.api.helpers import holding, small_task
from tests.golden import assert_golden
from tests.paths import ROOT


def test_build_shows_each_warning_as_a_task_warning(request: pytest.FixtureRequest) -> None:
    """An unreachable final state gives one TaskWarning, with the position and the text the
    CLI prints; ``t.warnings`` keeps it too. Pinned in tests/golden/api/build_warning.txt."""
    t, outs = small_task()  # 'failed' is declared, and nothing below leads to it
    holding(t, "a", outs)
    t.initial("a")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        t.build()
    shown = [w for w in caught if issubclass(w.category, TaskWarning)]
    assert len(shown) == 1 and len(t.warnings) == 1
    assert str(shown[0].message) == t.warnings[0].render()
    text = str(shown[0].message).replace(str(ROOT) + "/", "")
    assert_golden("api/build_warning.txt", text + "\n", request)


def test_a_task_without_warnings_shows_none() -> None:
    """No warning, nothing shown: the filter turns any TaskWarning into an error here."""
    t, outs = small_task()
    st = holding(t, "a", outs)
    st.until(time_in_state > 2 * s, "failed")
    t.initial("a")
    with warnings.catch_warnings():
        warnings.simplefilter("error", TaskWarning)
        t.build()
    assert t.warnings == []
