"""A small probe task built in code: approach, guarded move down, press, done."""

from __future__ import annotations

import math

from dsl.chains import FrameSpec
from dsl.control_modes import ForceMode, HoldMode, PositionMode, VelocityMode
from dsl.expression_tree import Call, Compare, Name, Num
from dsl.model import Defaults, Output, State, Task, Timeout, Transition
from dsl.robot_spec import Limits, RobotSpec
from dsl.scene_spec import SceneSpec, SensorSpec
from tests.solver.chains import estop_chain

N = (1, 1, -2, 0)
M = (1, 0, 0, 0)
S = (0, 0, 1, 0)


def probe_task(press_n: float = 10.0, max_force_n: float = 60.0) -> Task:
    coords = ("x", "y", "z", "phi", "theta", "psi")
    hold_rest = {c: HoldMode() for c in ("x", "y", "phi", "theta", "psi")}
    return Task(
        task="probe",
        robot=RobotSpec(joints=tuple(f"j{i}" for i in range(6)), flange="flange",
                        ft_sensor="ft", control_period_s=0.001,
                        limits=Limits(max_force_n=max_force_n, max_torque_nm=5.0,
                                      max_joint_speed_rad_s=math.radians(90))),
        scene=SceneSpec(name="fake", sensor=SensorSpec(filter_window_s=0.0)),
        frames={"slot": FrameSpec(source="scene", ref="slot"),
                "flange": FrameSpec(source="robot", ref="flange")},
        chains={"probe": estop_chain(0.15)},
        outputs={c: Output(expr=Name(id=c)) for c in coords},
        defaults=Defaults(position_gain_per_s=10.0, force_gain_m_per_s_n=0.0005,
                          torque_gain_rad_per_s_nm=0.3),
        initial="approach",
        final={"done": "success", "failed": "failure"},
        states={
            "approach": State(
                constraints={"x": PositionMode(setpoint_si=0.0), "y": PositionMode(setpoint_si=0.0),
                             "z": PositionMode(setpoint_si=0.02),
                             **{c: PositionMode(setpoint_si=0.0) for c in ("phi", "theta", "psi")}},
                transitions=(Transition(
                    condition=Compare(op="<", left=Call(fn="abs", args=(Call(
                        fn="error", args=(Name(id="z"),)),)),
                        right=Num(value_si=0.0002, dims=M)),
                    target="down"),),
                timeout=Timeout(after_s=2.0, target="failed")),
            "down": State(
                constraints={"z": VelocityMode(velocity_si=-0.02), **hold_rest},
                transitions=(Transition(condition=Compare(
                    op=">", left=Name(id="Fz"),
                    right=Num(value_si=3.0, dims=N, unit_text="N", written=3.0)),
                    target="press"),),
                timeout=Timeout(after_s=3.0, target="failed")),
            "press": State(
                constraints={"z": ForceMode(setpoint_si=press_n), **hold_rest},
                transitions=(Transition(condition=Compare(
                    op=">", left=Name(id="time_in_state"), right=Num(value_si=1.0, dims=S)),
                    target="done"),),
                timeout=Timeout(after_s=3.0, target="failed")),
        },
    )
