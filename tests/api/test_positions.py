"""Errors in code report the caller's line: the diagnostic points at the bad call."""

from __future__ import annotations

import pytest

from dsl.errors import Diagnostic, TaskFileError
from snapfit.api import DimensionError, Fz, N, Nm, TaskBuilder, mm, mm_s, s, time_in_state
from tests.api.helpers import holding, next_line, small_task

HERE = __file__


def _errors(t: TaskBuilder) -> list[Diagnostic]:
    with pytest.raises(TaskFileError) as info:
        t.build()
    return info.value.diagnostics


def _at(d: Diagnostic, line: int) -> None:
    assert d.pos is not None, d.render()
    assert (d.pos.file, d.pos.line) == (HERE, line), d.render()


def _only_error_at(t: TaskBuilder, line: int) -> Diagnostic:
    """build() refuses ``t`` with exactly one error, and it is at ``line`` of this file."""
    (d,) = _errors(t)
    _at(d, line)
    return d


def test_unknown_state_points_at_the_timeout_call() -> None:
    """An unknown timeout target is reported at the timeout() call, with a suggestion."""
    t, outs = small_task()
    st = holding(t, "a", outs[:0])
    st.hold(*outs)
    t.initial(st)
    bad = t.state("b")
    bad.hold(*outs)
    line = next_line()
    bad.timeout(2 * s, "faild")
    st.until(Fz > 1 * N, bad)
    d = _only_error_at(t, line)
    assert d.message.startswith("unknown state 'faild' (did you mean 'failed'?)")
    assert "bad.timeout(2 * s, \"faild\")" in d.source_line


def test_missing_exit_points_at_the_state_call() -> None:
    """A state without exits is reported at the state() call that made it."""
    t, outs = small_task()
    t.initial(holding(t, "a", outs))
    line = next_line()
    lost = t.state("lost")
    lost.hold(*outs)
    errors = [d for d in _errors(t) if "no exit" in d.message]
    assert len(errors) == 1
    _at(errors[0], line)


def test_force_setpoint_on_an_angle_output_points_at_the_force_call() -> None:
    """A setpoint of the wrong dimension for its output is reported at the constraint call."""
    t, (x, y, z, phi, theta, psi) = small_task()
    st = holding(t, "a", (x, y, z, theta, psi))
    t.initial(st)
    line = next_line()
    st.force(phi, 3 * N)
    assert _only_error_at(t, line).message == (
        "the force setpoint of 'phi' must be a torque [N m], got a force [N] ('N')")


def test_velocity_setpoint_of_wrong_unit_points_at_the_move_call() -> None:
    """move(z, -40 N) is a unit mismatch at the move() line."""
    t, (x, y, z, *rest) = small_task()
    st = holding(t, "a", (x, y, *rest))
    t.initial(st)
    line = next_line()
    st.move(z, -40 * N)
    assert "velocity setpoint of 'z' must be a velocity" in _only_error_at(t, line).message


def test_condition_type_error_points_at_the_comparison() -> None:
    """A condition dsl.check rejects (error() of a free output) points at its line."""
    t, outs = small_task()
    st = holding(t, "a", outs[:5])
    t.initial(st)
    from snapfit.api import error

    line = next_line()
    st.until(abs(error("psi")) < 1 * mm, "done")
    assert ("error(psi) needs 'psi' under position or hold control"
            in _only_error_at(t, line).message)


def test_build_reports_every_error_in_line_order() -> None:
    """build() raises one TaskFileError carrying all errors, each at its own line."""
    t, outs = small_task()
    st = holding(t, "a", outs[:5])
    t.initial(st)
    first = next_line()
    st.force(outs[5], 1 * N)
    second = next_line()
    st.until(Fz > 1 * N, "nowhere")
    errors = _errors(t)
    assert [d.pos.line for d in errors if d.pos] == [first, second]


def test_dimension_error_points_at_the_arithmetic() -> None:
    """Mixing dimensions raises at once, positioned at the user's expression."""
    line = next_line()
    with pytest.raises(DimensionError) as info:
        5 * mm + 2 * Nm
    _at(info.value.first, line + 1)


def test_missing_unit_points_at_the_call() -> None:
    """A bare number for a timeout is a missing unit, at the timeout() call."""
    t, outs = small_task()
    st = holding(t, "a", outs)
    line = next_line()
    with pytest.raises(DimensionError) as info:
        st.timeout(2, "done")  # type: ignore[arg-type]
    assert info.value.first.message == ("missing unit: a timeout is a time; "
                                        "give the number a unit, e.g. 2 * s")
    _at(info.value.first, line + 1)


def test_positions_are_kept_on_the_built_nodes() -> None:
    """The built model's nodes carry the caller's line as pos (excluded from equality)."""
    t, outs = small_task()
    line = next_line()
    st = t.state("a")
    st.hold(*outs[:2], *outs[3:])
    st.move(outs[2], 1 * mm_s)
    st.until(time_in_state > 1 * s, "done")
    st.timeout(2 * s, "failed")
    t.initial(st)
    task = t.build()
    state = task.states["a"]
    assert state.pos is not None and (state.pos.file, state.pos.line) == (HERE, line)
    z = state.constraints["z"]
    assert z.pos is not None and z.pos.line == line + 2
