"""The builder: what it makes of each call, the problems it reports, save()."""

from __future__ import annotations

import warnings
from collections.abc import Callable
from pathlib import Path

import pytest

import dsl
from dsl.chains import Translate
from dsl.errors import TaskFileError, TaskWarning
from snapfit.api import (
    DimensionError,
    Fz,
    N,
    Nm,
    RangeError,
    SaveError,
    SaveWarning,
    deg,
    deg_s,
    fixed,
    ft_sensor,
    limits,
    mm,
    mm_s,
    ms,
    s,
    save,
    time_in_state,
    translate,
    uniform,
    ur5e,
)
from tests.api.helpers import holding, next_line, shipped, small_task


def _messages(build: object) -> list[str]:
    with pytest.raises(TaskFileError) as info:
        build()  # type: ignore[operator]
    return [d.message for d in info.value.diagnostics]


def test_constraints_follow_the_output_order() -> None:
    """Constraints are listed in output order whatever the call order (as a YAML file)."""
    t, (x, y, z, *rest) = small_task()
    st = t.state("a")
    st.move(z, -1 * mm_s)
    st.hold(x, y, *rest)
    st.until(time_in_state > 1 * s, "done")
    st.timeout(2 * s, "failed")
    t.initial(st)
    assert list(t.build().states["a"].constraints) == ["x", "y", "z", "phi", "theta", "psi"]


def test_a_second_constraint_on_one_output_is_reported() -> None:
    """One constraint per output: the second call is an error at its line."""
    t, outs = small_task()
    st = holding(t, "a", outs)
    st.move(outs[2], 1 * mm_s)
    t.initial(st)
    (msg,) = _messages(t.build)
    assert msg.startswith("output 'z' already has a hold constraint in state 'a'")


def test_a_second_timeout_or_step_says_to_give_only_one() -> None:
    """A second timeout() of a state, or step() of an element: an error at the second call
    that names the first one's line, worded as the duplicate constraint is. It read "already
    has a timeout; give it one", as if the state had none."""
    t, (x, y, z, *rest) = small_task()
    st = holding(t, "approach", (x, y, z, *rest))
    first = next_line()
    st.timeout(2 * s, "failed")
    st.timeout(3 * s, "failed")
    down = t.element("Down", "press down")
    down.force(z, 5 * N)
    down.hold(x, y, *rest)
    step = next_line()
    down.step(z, -5 * mm)
    down.step(z, -6 * mm)
    t.initial(st)
    assert _messages(t.build) == [
        f"state 'approach' already has a timeout (at line {first}); give it only one",
        f"element 'Down' already has a step (at line {step}); give it only one"]


def test_a_chain_without_a_link_is_reported() -> None:
    """A chain needs its three links; a missing one is named."""
    t, outs = small_task()
    c = t.chain("other", o1="slot", f1="g1", f2="g2", o2="flange")
    c.o1_f1(translate(x="u"))
    c.f2_o2(fixed(xyz=(0 * mm, 0 * mm, 1 * mm)))
    t.initial(holding(t, "a", outs))
    assert "chain 'other' has no f1_f2 link: call .f1_f2(...) on it" in _messages(t.build)


def test_two_failure_targets_in_one_state_are_reported() -> None:
    """fail_if names the state's one failure state; a second, different one is an error."""
    t, outs = small_task()
    st = holding(t, "a", outs)
    st.fail_if(Fz > 50 * N, "failed")
    st.fail_if(Fz < -50 * N, "done")
    t.initial(st)
    assert _messages(t.build) == ["state 'a' already fails to 'failed'; a state has one "
                                  "failure state"]


def test_fail_if_sets_the_guard_and_its_target() -> None:
    """fail_if(cond, target) gives the state's fail_if list and on_failure."""
    t, outs = small_task()
    st = holding(t, "a", outs)
    st.fail_if(Fz > 50 * N, "failed")
    t.initial(st)
    state = t.build().states["a"]
    assert [c.to_text() for c in state.fail_if] == ["Fz > 50 N"]
    assert state.on_failure == "failed"


def test_no_initial_state_is_reported() -> None:
    """The initial state is a consequential choice: never taken silently."""
    t, outs = small_task()
    holding(t, "a", outs)
    assert "no initial state: call initial(state) on the task builder" in _messages(t.build)


def test_a_string_condition_is_refused() -> None:
    """Conditions are objects; text is never parsed (or evaluated) by the API."""
    t, outs = small_task()
    st = holding(t, "a", outs)
    with pytest.raises(TypeError, match="a string is never parsed here"):
        st.until("Fz > 5 N", "done")


def test_limits_and_distributions_check_units() -> None:
    """Robot limits and uncertainties take quantities of their dimension."""
    with pytest.raises(DimensionError, match=r"a force limit must be a force \[N\]"):
        limits(force=60 * Nm, torque=5 * Nm, joint_speed=60 * deg_s)
    with pytest.raises(DimensionError, match="mix a length"):
        uniform(-3 * mm, 3 * deg)
    with pytest.raises(TaskFileError, match="a force limit is above 0 N and at most 1000 N"):
        limits(force=-1 * N, torque=5 * Nm, joint_speed=60 * deg_s)


@pytest.mark.parametrize("build", [
    lambda: limits(force=1e999 * N, torque=5 * Nm, joint_speed=60 * deg_s),
    lambda: limits(force=float("nan") * N, torque=5 * Nm, joint_speed=60 * deg_s),
    lambda: ur5e(limits=limits(force=60 * N, torque=5 * Nm, joint_speed=60 * deg_s),
                 period=1e-9 * ms),
    lambda: ft_sensor(filter=10 * ms, force_range=-1 * N),
    lambda: uniform(-3 * mm, 1e400 * mm),
])
def test_non_finite_and_out_of_range_quantities_are_refused_at_the_call(
        build: Callable[[], object]) -> None:
    """The builder checks each field's range (dsl.fields) as the task files do: no
    infinite force limit, no zero period; the error is a TaskFileError at the call."""
    with pytest.raises(RangeError, match="is out of range; ") as e:
        build()
    assert e.value.diagnostics[0].pos is not None
    assert e.value.diagnostics[0].pos.file.endswith("test_builder.py")


def test_the_builder_refuses_an_infinite_velocity_with_the_task_files_message() -> None:
    """move(z, 1e400 mm/s): the velocity setpoint must be finite, as in both syntaxes."""
    t, outs = small_task()
    st = t.state("a")
    with pytest.raises(RangeError, match="a velocity setpoint is a finite number"):
        st.move(outs[2], 1e400 * mm_s)


def test_build_keeps_warnings() -> None:
    """Warnings do not stop build(); they are kept on the builder."""
    t, outs = small_task()
    a = holding(t, "a", outs)
    a.timeout(2 * s, "failed")
    t.initial(a)
    orphan = t.state("orphan")
    orphan.free(*outs)  # said to be free: no warning of outputs left out
    orphan.timeout(1 * s, "done")
    with pytest.warns(TaskWarning, match="state 'orphan' is unreachable"):
        t.build()
    assert [w.message for w in t.warnings] == [
        "state 'orphan' is unreachable from 'a': no exit of a state the run can reach leads "
        "to it, so it never runs"]


# --- save ------------------------------------------------------------------------------------


def test_save_refuses_an_unknown_extension(tmp_path: Path) -> None:
    """The syntax is chosen by extension; others are named in the error."""
    with pytest.raises(SaveError, match=r"\.yaml, \.yml, \.task"):
        save(shipped(), tmp_path / "task.json")


def test_save_writes_and_never_overwrites(tmp_path: Path) -> None:
    """save() writes the .task writer's text, and refuses a path that exists. The shipped
    task's snap model is not beside the new file: a SaveWarning says so."""
    with pytest.warns(SaveWarning, match=r"snap model 'models/snap.json' is read from the "
                                         r"saved file's folder, .*, where there is no such"):
        path = save(shipped(), tmp_path / "t.task")
    written = dsl.write_task(shipped())
    assert path.read_text(encoding="utf-8") == written
    with pytest.raises(SaveError, match="never overwrites"):
        save(shipped(), path)
    assert path.read_text(encoding="utf-8") == written


def test_saved_yaml_loads_back_equal(tmp_path: Path) -> None:
    """A task saved as YAML loads back into an equal task."""
    task = shipped()
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "snap.json").write_text("{}")  # beside it: no warning
    with warnings.catch_warnings():
        warnings.simplefilter("error", SaveWarning)
        path = save(task, tmp_path / "estop.yaml")
    assert dsl.to_json(dsl.load(path)) == dsl.to_json(task)


def test_model_nodes_are_the_dsl_model() -> None:
    """The parts are dsl.model nodes, not look-alikes."""
    assert isinstance(translate(z="-z_u", uncertain=True), Translate)
    assert translate(z="-z_u").axes[0].sign == -1


# --- run -------------------------------------------------------------------------------------


def test_run_with_out_writes_the_cli_files(tmp_path: Path) -> None:
    """run(task, seed, out) writes trace, summary and plot into a new folder, as the CLI."""
    import json

    from snapfit.api import run

    report = run(shipped(), seed=1, out=tmp_path)
    assert report.success, report.result.reason
    assert report.out_dir is not None and report.out_dir.parent == tmp_path
    assert {p.name for p in report.files} == {"trace.csv", "trace.json", "summary.json",
                                             "states.png"}
    written = json.loads((report.out_dir / "summary.json").read_text(encoding="utf-8"))
    assert written["success"] is True and written["seed"] == 1


def test_builder_keywords_are_the_task_files_keys_with_a_did_you_mean() -> None:
    """ur5e/ft_sensor/gains take the files' keys; an old or misspelt one names the new."""
    lim = limits(force=60 * N, torque=5 * Nm, joint_speed=60 * deg_s)
    with pytest.raises(TypeError, match=r"'control_period' \(did you mean 'period'\?\)"):
        ur5e(limits=lim, control_period=1 * ms)
    with pytest.raises(TypeError, match=r"'noise_force' \(did you mean 'force_noise'\?\)"):
        ft_sensor(filter=10 * ms, noise_force=0.05 * N)
    with pytest.raises(TypeError, match="missing the keyword argument filter"):
        ft_sensor(force_noise=0.05 * N)
