"""A small valid task to break on purpose: the shipped task's robot and scene, one chain."""

from __future__ import annotations

import sys

import dsl
from dsl.builder.task import TaskBuilder as TextBuilder
from dsl.model import Task
from dsl.scene_spec import SceneSpec
from snapfit.api import (
    Signal,
    StateBuilder,
    TaskBuilder,
    rotate_zyx,
    s,
    time_in_state,
    translate,
)
from tests.paths import TASKS

ESTOP = TASKS / "estop_button.yaml"


def shipped() -> Task:
    return dsl.load(ESTOP)


def next_line() -> int:
    """The line after the caller's: where the call under test is written."""
    return sys._getframe(1).f_lineno + 1


def small_task(builder: type[TextBuilder] = TaskBuilder, scene: SceneSpec | None = None
               ) -> tuple[TextBuilder, tuple[Signal, ...]]:
    """A builder with robot, scene, gains, two frames, a 6-DOF chain, outputs and finals.
    ``builder``: snapfit.api's (build() reads the model files named), or dsl's (the text
    alone); ``scene``: the shipped task's unless given."""
    y = shipped()
    t = builder("small", robot=y.robot, scene=scene or y.scene, gains=y.defaults)
    t.frame("slot", scene="slot")
    t.frame("flange", robot="flange")
    c = t.chain("c", o1="slot", f1="f1", f2="f2", o2="flange")
    c.o1_f1(translate(x="x", y="y", z="z"))
    c.f1_f2(rotate_zyx("phi", "theta", "psi"))
    c.f2_o2()
    outs = t.outputs("x", "y", "z", "phi", "theta", "psi")
    t.success("done")
    t.failure("failed")
    return t, outs


def holding(t: TaskBuilder, name: str, outs: tuple[Signal, ...]) -> StateBuilder:
    """A valid state holding ``outs``, leaving for 'done' after 1 s (no timeout yet)."""
    st = t.state(name)
    st.hold(*outs)
    st.until(time_in_state > 1 * s, "done")
    return st
