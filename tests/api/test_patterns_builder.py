"""The builder's search patterns and changing setpoints give the model the text gives."""

from __future__ import annotations

import json

import pytest

import dsl
from dsl.control_modes import PositionMode, SpiralMode, WiggleMode
from dsl.errors import TaskWarning
from dsl.text.writer import write_task
from snapfit.api import N, deg, entries, mm, mm_s, rate, s, stalled, time_in_state
from tests.api.helpers import small_task


def test_spiral_wiggle_and_a_ramp_build_the_modes_and_save_as_text() -> None:
    """``spiral()``, ``wiggle()`` and a position that reads ``time_in_state`` build the
    modes of the .task syntax, and the task written by the writers loads back equal."""
    t, (x, y, z, phi, theta, psi) = small_task()
    st = t.state("search")
    st.spiral(x, y, pitch=1.5 * mm, speed=10 * mm_s, radius=5 * mm)
    st.position(z, -2 * mm_s * time_in_state, relative=True)
    st.wiggle(psi, 2 * deg, 3 / s)
    st.force(theta, 0.001 * N * mm / s * time_in_state)
    st.hold(phi)
    st.until(time_in_state > 1 * s, "done")
    st.timeout(2 * s, "failed")
    t.initial(st)
    with pytest.warns(TaskWarning, match="can reach [+]-90 deg, where the ZYX angles are singular"):
        task = t.build()
    c = task.states["search"].constraints
    assert isinstance(c["x"], SpiralMode) and c["x"].partner == "y"
    assert isinstance(c["psi"], WiggleMode) and c["psi"].frequency_hz == pytest.approx(3.0)
    assert isinstance(c["z"], PositionMode) and c["z"].expr is not None
    text = write_task(task)
    assert "spiral x y pitch 1.5 mm speed 10 mm/s radius 5 mm" in text
    back = dsl.load_text(text, "b.task", "task")
    assert json.loads(dsl.to_json(back)) == json.loads(dsl.to_json(task))


def test_the_spirals_second_output_takes_no_other_constraint() -> None:
    """A hold on the spiral's partner is reported at build(), naming the spiral."""
    t, (x, y, z, phi, theta, psi) = small_task()
    st = t.state("search")
    st.spiral(x, y, pitch=1.5 * mm, speed=10 * mm_s, radius=5 * mm)
    st.hold(y, z, phi, theta, psi)
    st.until(time_in_state > 1 * s, "done")
    t.initial(st)
    with pytest.raises(dsl.TaskFileError) as e:
        t.build()
    assert "output 'y' already has a spiral constraint" in str(e.value)


def test_rate_and_stalled_build_the_conditions_the_text_writes() -> None:
    """``stalled(z, 1 * mm_s, 0.2 * s)`` and ``rate(z) < -5 * mm_s`` are the task
    language's ``stalled(z, 1 mm/s, 0.2 s)`` and ``rate(z) < -5 mm/s``, typed at build()."""
    t, (x, y, z, phi, theta, psi) = small_task()
    st = t.state("press")
    st.force(z, 3 * N)
    st.hold(x, y, phi, theta, psi)
    st.until(stalled(z, 1 * mm_s, 0.2 * s), "done")
    st.until(rate(z) < -5 * mm_s, "failed")
    t.initial(st)
    task = t.build()
    texts = [tr.condition.to_text() for tr in task.states["press"].transitions]
    assert texts == ["stalled(z, 1 mm/s, 0.2 s)", "rate(z) < -5 mm/s"]


def test_entries_counts_a_state_given_by_handle_or_name() -> None:
    """``entries(st) >= 3`` is the language's ``entries(push) >= 3``; the retry loop it
    bounds gives no cycle warning."""
    t, (x, y, z, phi, theta, psi) = small_task()
    push = t.state("push")
    push.force(z, 3 * N)
    push.hold(x, y, phi, theta, psi)
    push.until((time_in_state > 1 * s) & (entries(push) >= 3), "failed")
    push.until(time_in_state > 1 * s, "push")
    push.until(z < -5 * mm, "done")
    t.initial(push)
    task = t.build()
    assert task.states["push"].transitions[0].condition.to_text() == \
        "time_in_state > 1 s and entries(push) >= 3"
    assert not [d for d in dsl.check(task) if "cycle" in d.message]


def test_store_returns_a_signal_later_states_read() -> None:
    """``wall = st.store("wall_y", y, on_exit=True)`` is ``store wall_y = y on exit``, and
    ``y < wall - 2 * mm`` a condition of a later state."""
    t, (x, y, z, phi, theta, psi) = small_task()
    search = t.state("search")
    search.move(y, -5 * mm_s)
    search.hold(x, z, phi, theta, psi)
    wall = search.store("wall_y", y, on_exit=True)
    search.until(time_in_state > 1 * s, "back")
    back = t.state("back")
    back.move(y, 5 * mm_s)
    back.hold(x, z, phi, theta, psi)
    back.until(y > wall + 2 * mm, "done")
    back.timeout(2 * s, "failed")
    t.initial(search)
    task = t.build()
    assert write_task(task).count("store wall_y = y on exit") == 1
    assert task.states["back"].transitions[0].condition.to_text() == "y > wall_y + 2 mm"
