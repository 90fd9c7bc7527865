"""The builder's search patterns and changing setpoints give the model the text gives."""

from __future__ import annotations

import json

import pytest

import dsl
from dsl import model as m
from dsl.text.writer import write_task
from snapfit.api import N, deg, mm, mm_s, rate, s, stalled, time_in_state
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
    t.initial(st)
    task = t.build()
    c = task.states["search"].constraints
    assert isinstance(c["x"], m.SpiralMode) and c["x"].partner == "y"
    assert isinstance(c["psi"], m.WiggleMode) and c["psi"].frequency_hz == pytest.approx(3.0)
    assert isinstance(c["z"], m.PositionMode) and c["z"].expr is not None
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
