"""Public arm files as downloaded (issue 10): robosuite's UR5e and iiwa (MJCF, torque motors,
no sites) and pybullet_data's KUKA iiwa (URDF, no actuators).

The files are never copied into the repository: the ``arms`` extra installs the packages
that ship them (``.ci/run`` installs it); without them these tests skip and say so. Each
task here is the shipped e-stop task with only its robot section changed to name the file
and its flange body.
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

import dsl
from dsl.errors import TaskFileError
from runtime.joint_shaping import LIMIT_MARGIN_RAD
from runtime.run_result import Status
from sim import ArmFile
from sim.arm import ADDED_FT_SITE, prepare_arm
from sim.arm_drive import gain_reports, stability_problems
from sim.arm_ik import UnreachableError, solve_home
from sim.estop_scene import ESTOP_HOME_Q_BY_SLOT
from snapfit.cli import main
from snapfit.robot_file import builtin_flange_pose
from snapfit.runner import compile_for_scene, run_episode
from tests.paths import beside_task_models

ROOT = Path(__file__).resolve().parents[2]
ESTOP = ROOT / "tasks" / "estop_button.task"

# (package, file in it, flange body, joints)
ARMS = {
    "robosuite_ur5e": ("robosuite", "models/assets/robots/ur5e/robot.xml", "right_hand", 6),
    "robosuite_iiwa": ("robosuite", "models/assets/robots/iiwa/robot.xml", "right_hand", 7),
    "pybullet_iiwa_urdf": ("pybullet_data", "kuka_iiwa/model.urdf", "lbr_iiwa_link_7", 7),
}


def arm_path(key: str) -> Path:
    """The arm file inside its installed package, or skip: the ``arms`` extra is absent."""
    package, rel, _, _ = ARMS[key]
    spec = importlib.util.find_spec(package)  # finds the package without importing it
    if spec is None or not spec.submodule_search_locations:
        pytest.skip(f"{package} is not installed (pip install -e '.[arms]' and, for "
                    "robosuite, pip install --no-deps robosuite==1.5.2, as .ci/run does)")
    return Path(next(iter(spec.submodule_search_locations))) / rel


def task_for(key: str, folder: Path) -> Path:
    """The shipped e-stop task with only the robot section's arm lines changed."""
    _, _, flange, _ = ARMS[key]
    text = ESTOP.read_text()
    new, n = re.subn(r"robot ur5e:.*?\n(    period)",
                     f'robot:\n    mjcf "{arm_path(key)}"\n    flange {flange}\n\\1', text,
                     count=1, flags=re.S)
    assert n == 1
    path = beside_task_models(folder) / f"{key}.task"  # its snap model beside it
    path.write_text(new)
    return path


@pytest.mark.parametrize("key", sorted(ARMS))
def test_an_arm_file_prepares_with_only_its_flange_and_stays_untouched(key: str) -> None:
    """Joints from the base to the flange, the impedance drive, sites added in memory only."""
    path = arm_path(key)
    before = path.read_bytes()
    arm = prepare_arm(ArmFile(path, (), ARMS[key][2]))
    assert len(arm.joints) == ARMS[key][3]
    assert arm.drive == "impedance"
    assert arm.ft_site == ADDED_FT_SITE
    assert path.read_bytes() == before


@pytest.mark.parametrize("key", sorted(ARMS))
def test_home_by_ik_reaches_the_start_pose_within_the_joint_limits(key: str) -> None:
    arm = prepare_arm(ArmFile(arm_path(key), (), ARMS[key][2]))
    model = arm.spec.compile()
    pos, rot = builtin_flange_pose(ESTOP_HOME_Q_BY_SLOT[3])
    home = solve_home(model, arm.joints, arm.flange_site, pos, rot)
    data = mujoco.MjData(model)
    ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in arm.joints]
    data.qpos[[model.jnt_qposadr[j] for j in ids]] = home
    mujoco.mj_kinematics(model, data)
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, arm.flange_site)
    assert np.linalg.norm(data.site_xpos[site] - pos) < 1e-4
    assert np.allclose(data.site_xmat[site].reshape(3, 3), rot, atol=1e-3)
    for j, q in zip(ids, home, strict=True):
        assert model.jnt_range[j, 0] <= q <= model.jnt_range[j, 1]


def test_an_unreachable_start_says_by_how_much() -> None:
    arm = prepare_arm(ArmFile(arm_path("pybullet_iiwa_urdf"), (), "lbr_iiwa_link_7"))
    with pytest.raises(UnreachableError) as info:
        solve_home(arm.spec.compile(), arm.joints, arm.flange_site,
                   np.array([3.0, 0.0, 0.5]), np.eye(3))
    assert info.value.position_error_m > 1.0
    assert "misses it by" in str(info.value) and " mm and " in str(info.value)


def test_a_stiff_servo_on_a_light_wrist_is_named_with_the_bound_and_the_fix() -> None:
    """The issue's case: kp 5000 on a wrist of ~1e-4 kg m^2 cannot be integrated at 1 ms."""
    reports = gain_reports(["wrist_3"], "servo", [5000.0], np.array([1.3e-4]), 1e-3)
    (problem,) = stability_problems(reports, 1e-3)
    assert "joint 'wrist_3': gain 5000 N m/rad" in problem
    assert "kp <= I / dt^2 = 130 N m/rad" in problem
    assert 'add armature="0.00487"' in problem
    ok = gain_reports(["wrist_3"], "servo", [100.0], np.array([1.3e-4]), 1e-3)
    assert stability_problems(ok, 1e-3) == []


@pytest.mark.parametrize("key", ["robosuite_ur5e", "pybullet_iiwa_urdf"])
def test_the_estop_task_succeeds_on_the_file_as_downloaded(key: str, tmp_path: Path) -> None:
    """Seed 0 on the file with torque motors / no actuators: success, and the truth agrees."""
    report = run_episode(compile_for_scene(dsl.load(task_for(key, tmp_path))), seed=0)
    assert report.result.status is Status.SUCCEEDED, report.result.reason
    assert report.sim_truth["seated"] and report.sim_truth["snapped"]


def test_an_edge_pass_of_the_ridge_is_a_snap(tmp_path: Path) -> None:
    """Seed 13 on robosuite's UR5e: the switch comes down slightly turned and the ridge
    passes the hook's edge, deflecting it 0.0148 rad, not the usual 0.04. The pull test
    holds (success), and the truth calls it snapped, with a snap time: an arming threshold
    of 0.015 rad called it unsnapped and 15 of 200 seeds disagreed."""
    report = run_episode(compile_for_scene(dsl.load(task_for("robosuite_ur5e", tmp_path))), 13)
    assert report.result.status is Status.SUCCEEDED, report.result.reason
    assert report.sim_truth["snapped"] and report.sim_truth["snap_time_s"] is not None


def test_robosuite_iiwa_keeps_its_elbow_inside_its_range_and_succeeds(tmp_path: Path) -> None:
    """The e-stop approach takes robosuite's iiwa elbow (joint 4, range +-120 deg) to about
    119 deg: the run keeps every joint inside its range less the shaping margin and still
    succeeds (with a 2 deg margin it stalled against it)."""
    task = dsl.load(task_for("robosuite_iiwa", tmp_path))
    report = run_episode(compile_for_scene(task), seed=0)
    assert report.result.status is Status.SUCCEEDED, report.result.reason
    q = np.column_stack([report.result.trace.column(f"q{j}_rad") for j in range(7)])
    elbow_hi = np.radians(120.0) - LIMIT_MARGIN_RAD
    assert q[:, 3].max() > np.radians(118.0)  # the elbow does go near its limit here
    assert q[:, 3].max() <= elbow_hi + 1e-3  # and the clamp keeps it out of the margin


def test_a_flange_the_file_lacks_lists_its_sites_and_bodies(tmp_path: Path) -> None:
    path = task_for("robosuite_ur5e", tmp_path)
    path.write_text(path.read_text().replace("flange right_hand", "flange hand"))
    with pytest.raises(TaskFileError) as info:
        compile_for_scene(dsl.load(path))
    assert "no site or body named 'hand'" in str(info.value)
    assert "right_hand" in str(info.value)


def test_robot_command_describes_the_file(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", str(arm_path("robosuite_ur5e"))]) == 0
    out = capsys.readouterr().out
    assert "candidate flange bodies: right_hand" in out
    assert "torque motor (limit 150 N m): snapfit's impedance" in out
    assert "home (e-stop slot 3, by IK):" in out
    assert "effective mass at the flange along its z axis" in out


def test_the_impedance_drive_scales_a_command_step_to_its_acceleration_bound(
        tmp_path: Path) -> None:
    """A step from rest to 1 rad/s at the wrist (and 0.1 at the base) is taken as the same
    direction scaled to IMPEDANCE_MAX_JOINT_ACCEL_RAD_S2 * T at first, then grows by that
    much per period; a stop (command zero) is taken at once."""
    from sim.arm_drive import IMPEDANCE_MAX_JOINT_ACCEL_RAD_S2 as A
    from snapfit.episode import build_episode

    robot = build_episode(dsl.load(task_for("pybullet_iiwa_urdf", tmp_path)), 0).robot
    period = robot.control_period_s
    asked = np.zeros(robot.n_joints)
    asked[-1], asked[0] = 1.0, 0.1
    for k in (1, 2):
        before = robot.servo_references.copy()
        robot.command_joint_velocities(asked)
        robot.step()
        taken = (robot.servo_references - before) / period
        np.testing.assert_allclose(taken, asked * k * A * period, rtol=1e-6, atol=1e-9)
    before = robot.servo_references.copy()
    robot.command_joint_velocities(np.zeros(robot.n_joints))
    robot.step()
    np.testing.assert_allclose(robot.servo_references, before, atol=1e-12)


def test_check_warns_where_the_impact_cap_lowers_a_speed(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The iiwa (7.5 kg at the flange): the fast z search's 40 mm/s would hit the box top
    with ~160 N (over the 120 N raw_force) and the push's 20 mm/s free-space speed with
    ~80 N (over the 60 N force): check names both, positioned, with mass and stiffness."""
    path = task_for("robosuite_iiwa", tmp_path)
    assert main(["check", str(path)]) == 0
    err = capsys.readouterr().err
    assert "warning: state 'fast_z_search': its approach speed on z, 40 mm/s, is capped" in err
    assert "warning: state 'push': its force loop's free-space speed on z, 20 mm/s" in err
    assert "contact stiffness 2.2e+06 N/m" in err and "kg along the motion" in err
    assert main(["check", "--strict", str(path)]) == 2


@pytest.mark.parametrize("key", sorted(ARMS))
def test_the_arm_files_add_nothing_but_contacts_to_the_tools_cfrc_ext(
        key: str, tmp_path: Path) -> None:
    """No equality and no flex in the scene around the file: the true net contact force
    on the tool is read from cfrc_ext (sim.contact_peak.ContactPeak), not summed from contacts."""
    from sim.contact_peak import cfrc_ext_is_contacts_only
    from snapfit.episode import build_episode

    episode = build_episode(dsl.load(task_for(key, tmp_path)), 0)
    assert episode.sim.model.neq == 0 and cfrc_ext_is_contacts_only(episode.sim.model)
    assert episode.robot.contact_peak.reads_cfrc_ext


def test_a_home_outside_a_joints_range_is_refused_at_the_home_line(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """robosuite's UR5e elbow turns +-180 deg; a home of 200 deg passed check (the language
    allows +-360 deg) and the run started with the servo pulling the elbow back into range.
    It is refused at the home line, naming the joint, the value and the range."""
    path = task_for("robosuite_ur5e", tmp_path)
    text = path.read_text().replace(
        "    period", "    home 0 deg, -90 deg, 200 deg, -90 deg, -90 deg, 0 deg\n    period", 1)
    path.write_text(text)
    home_line = text.split("\n").index(
        "    home 0 deg, -90 deg, 200 deg, -90 deg, -90 deg, 0 deg") + 1
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert (f"{path}:{home_line}:5: error: joint 'elbow_joint' is at 200 deg at home, outside "
            f"its range -180 .. 180 deg") in err
