"""The e-stop scene around an arm from an MJCF file: same scene, same physics, clear errors.

The reference is the built-in arm's own MJCF text written to a file: built through the file
path, the scene must be the built-in scene (flange pose, F/T readings while pressing).
Small hand-written arms check what the built-in arm cannot: degrees, rotated flanges,
robot geoms' collision bits, and each element a robot file can get wrong.
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from sim import (
    ESTOP_HOME_Q,
    TOOL_LENGTH_NOMINAL_M,
    UR5E_FLANGE_SITE,
    UR5E_FT_SITE,
    UR5E_JOINT_NAMES,
    ArmFile,
    EstopSceneParams,
    MujocoSim,
    RobotModelError,
    SimTruth,
    build_estop_model,
    estop_mjcf,
)
from sim.arm import prepare_arm
from sim.estop_scene import BOX_BODY, SWITCH_BODY, TOOL_BODY, hook_joint_name
from sim.physics import (
    _OPTION_FIELDS,
    CCD_TOLERANCE_M,
    CONTACT_SOLREF,
    IMPRATIO,
    TIMESTEP_S,
)
from sim.ur5e import ur5e_mjcf
from tests.sim.arm_in_scene import arm_in_scene
from tests.sim.cartesian_press import press_into_slot

_BODY = mujoco.mjtObj.mjOBJ_BODY
_GEOM = mujoco.mjtObj.mjOBJ_GEOM
_SITE = mujoco.mjtObj.mjOBJ_SITE


def _write(tmp_path: Path, text: str, name: str = "arm.xml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _ur5e_file(tmp_path: Path, with_sensors: bool = True) -> ArmFile:
    path = _write(tmp_path, ur5e_mjcf(with_sensors=with_sensors))
    return ArmFile(path, UR5E_JOINT_NAMES, UR5E_FLANGE_SITE, UR5E_FT_SITE)


def _toy_arm(
    compiler: str = 'angle="degree"',
    flange_quat: str = "1 0 0 0",
    extra_body: str = "",
    actuators: str | None = None,
    option: str = "",
    ft_site_body: str = "link2",
) -> str:
    """A two-joint arm standing over the box; its own geoms collide with each other."""
    if actuators is None:
        actuators = '<position joint="j1" kp="500" dampratio="1"/>' \
                    '<position joint="j2" kp="500" dampratio="1"/>'
    ft_in_link2 = '<site name="ft" pos="0 0 0.3"/>' if ft_site_body == "link2" else ""
    ft_in_link1 = '<site name="ft" pos="0 0 0.1"/>' if ft_site_body == "link1" else ""
    return f"""<mujoco model="toy">
<compiler {compiler}/>
{option}
<default><geom contype="1" conaffinity="1" solref="0.02 1"/></default>
<worldbody>
<body name="link1" pos="0.45 0 0.6">
  <joint name="j1" type="hinge" axis="0 0 1" range="-90 90"/>
  <geom name="g1" type="capsule" fromto="0 0 0 0 0 0.1" size="0.03"/>
  {ft_in_link1}
  <body name="link2" pos="0 0 0.1" quat="0 1 0 0">
    <joint name="j2" type="hinge" axis="0 1 0"/>
    <geom name="g2" type="capsule" fromto="0 0 0 0 0 0.3" size="0.02"/>
    <geom name="g2_visual" type="sphere" size="0.01" contype="0" conaffinity="0"/>
    <site name="flange" pos="0 0 0.3" quat="{flange_quat}"/>
    {ft_in_link2}
  </body>
</body>
{extra_body}
</worldbody>
<actuator>{actuators}</actuator>
</mujoco>"""


def _toy(tmp_path: Path, **kw: str) -> ArmFile:
    return ArmFile(_write(tmp_path, _toy_arm(**kw)), ("j1", "j2"), "flange", "ft")


# --- the built-in arm through the file path -------------------------------------------------


@pytest.fixture()
def file_robot(tmp_path: Path) -> ArmFile:
    return _ur5e_file(tmp_path)


def test_flange_pose_at_home_equals_the_builtin_scene(file_robot: ArmFile) -> None:
    """The file-built scene compiles and its flange at home is the built-in's to 1e-9 m."""
    poses = []
    for robot in (None, file_robot):
        model = build_estop_model(EstopSceneParams(), robot)
        data = mujoco.MjData(model)
        for name, q in zip(UR5E_JOINT_NAMES, ESTOP_HOME_Q, strict=True):
            data.joint(name).qpos[0] = q
        mujoco.mj_forward(model, data)
        flange = mujoco.mj_name2id(model, _SITE, UR5E_FLANGE_SITE)
        poses.append((data.site_xpos[flange].copy(), data.site_xmat[flange].copy()))
    (p0, r0), (p1, r1) = poses
    assert np.abs(p1 - p0).max() < 1e-9
    assert np.abs(r1 - r0).max() < 1e-9


@pytest.mark.parametrize("with_sensors", [True, False])
def test_ft_sensor_reads_the_builtin_wrench_at_rest_and_while_pressing(
    tmp_path: Path, with_sensors: bool
) -> None:
    """Tare (gravity) and a scripted press read the same wrench as the built-in scene,
    also when the file has no F/T sensors and the scene adds them."""
    file_robot = _ur5e_file(tmp_path, with_sensors)
    params = EstopSceneParams(box_dx_m=0.001, z_u_m=0.002)
    results = []
    for robot in (None, file_robot):
        rb, truth = arm_in_scene(build_estop_model(params, robot))
        tare = rb.save_state()["tare"]
        log = press_into_slot(rb, truth, 3, TOOL_LENGTH_NOMINAL_M + params.z_u_m, duration_s=3.0)
        results.append((np.array(tare), np.array(log.fz_raw_n), log.final))
    (tare0, fz0, final0), (tare1, fz1, final1) = results
    assert np.linalg.norm(tare0[:3]) > 1.0  # the tool's weight is in the tare
    assert np.abs(tare1 - tare0).max() < 1e-9
    assert np.abs(fz0).max() > 10.0  # it did press
    assert np.abs(fz1 - fz0).max() < 1e-6
    assert final0 is not None and final1 is not None
    assert final1.snapped == final0.snapped


def test_added_sensors_sit_at_the_named_ft_site(tmp_path: Path) -> None:
    """A file without sensors gets one <force> and one <torque> at the F/T site."""
    model = build_estop_model(EstopSceneParams(), _ur5e_file(tmp_path, with_sensors=False))
    ft = mujoco.mj_name2id(model, _SITE, UR5E_FT_SITE)
    kinds = sorted(int(model.sensor_type[s]) for s in range(model.nsensor)
                   if model.sensor_objid[s] == ft)
    assert kinds == sorted([int(mujoco.mjtSensor.mjSENS_FORCE),
                            int(mujoco.mjtSensor.mjSENS_TORQUE)])
    assert model.sensor("ft_sensor_force").objid[0] == ft


# --- what the scene does to a foreign robot file -------------------------------------------


def test_scene_options_are_pinned_whatever_the_robot_file_sets(tmp_path: Path) -> None:
    """Timestep, integrator, cone, impratio, the convex collider's tolerance and flags are
    the scene's, not the file's."""
    option = ('<option timestep="0.004" integrator="Euler" cone="pyramidal" impratio="1" '
              'iterations="3" ccd_tolerance="0.001">'
              '<flag contact="disable" multiccd="disable"/></option>')
    model = build_estop_model(EstopSceneParams(), _toy(tmp_path, option=option))
    assert model.opt.timestep == TIMESTEP_S
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert model.opt.impratio == IMPRATIO
    assert model.opt.ccd_tolerance == CCD_TOLERANCE_M
    assert model.opt.disableflags == 0 and model.opt.enableflags == 0
    assert model.opt.iterations == mujoco.MjModel.from_xml_string("<mujoco/>").opt.iterations


def test_every_physics_option_is_pinned() -> None:
    """The pinned list covers every field of MjSpec.option (a new MuJoCo field fails here)."""
    fields = {a for a in dir(mujoco.MjSpec().option) if not a.startswith("_")}
    assert fields == set(_OPTION_FIELDS)


def test_robot_geoms_collide_only_with_the_scene_and_keep_their_contact_settings(
    tmp_path: Path,
) -> None:
    """Colliding robot geoms get contype 1, conaffinity 0; visual ones stay off; solref kept;
    the scene's own geoms carry the project's contact settings."""
    model = build_estop_model(EstopSceneParams(friction=0.5), _toy(tmp_path))
    g1, g2, vis = (mujoco.mj_name2id(model, _GEOM, n) for n in ("g1", "g2", "g2_visual"))
    for g in (g1, g2):
        assert (model.geom_contype[g], model.geom_conaffinity[g]) == (1, 0)
        assert np.allclose(model.geom_solref[g], [0.02, 1.0])
        assert model.geom_friction[g, 0] == 1.0  # MuJoCo's default, as the file leaves it
    assert (model.geom_contype[vis], model.geom_conaffinity[vis]) == (0, 0)
    for name in ("floor", "plate_0", "seat_3", "adapter", "switch_block"):
        g = mujoco.mj_name2id(model, _GEOM, name)
        assert np.allclose(model.geom_solref[g][0], CONTACT_SOLREF[0] if name != "seat_3"
                           else 0.015)
        assert model.geom_friction[g, 0] == 0.5


def test_scene_angles_keep_their_units_in_a_robot_file_in_degrees(tmp_path: Path) -> None:
    """The scene's parts compile with their own (radian) settings inside a degree file."""
    model = build_estop_model(EstopSceneParams(), _toy(tmp_path))
    default = build_estop_model(EstopSceneParams())
    hook = hook_joint_name(3)
    assert np.allclose(model.joint(hook).range, default.joint(hook).range)
    assert np.allclose(model.joint("j1").range, [-math.pi / 2, math.pi / 2])
    assert model.body(SWITCH_BODY).mass[0] == pytest.approx(default.body(SWITCH_BODY).mass[0])


def test_tool_hangs_along_the_flange_z_axis_of_a_rotated_flange(tmp_path: Path) -> None:
    """The tool's frame is the flange site's: the switch bottom is L + z_u along flange z."""
    quat = [math.cos(0.3), math.sin(0.3) * 0.6, 0.0, math.sin(0.3) * 0.8]
    robot = _toy(tmp_path, flange_quat=" ".join(map(str, quat)))
    params = EstopSceneParams(z_u_m=0.003)
    model = build_estop_model(params, robot)
    data = mujoco.MjData(model)
    data.joint("j1").qpos[0] = 0.4
    data.joint("j2").qpos[0] = -0.2
    mujoco.mj_forward(model, data)
    flange = mujoco.mj_name2id(model, _SITE, "flange")
    r = data.site_xmat[flange].reshape(3, 3)
    tool = model.body(TOOL_BODY).id
    assert np.allclose(data.xpos[tool], data.site_xpos[flange], atol=1e-12)
    assert np.allclose(data.xmat[tool].reshape(3, 3), r, atol=1e-12)
    bottom = data.xpos[model.body(SWITCH_BODY).id]
    expected = data.site_xpos[flange] + r[:, 2] * (TOOL_LENGTH_NOMINAL_M + params.z_u_m)
    assert np.allclose(bottom, expected, atol=1e-12)
    assert SimTruth(MujocoSim(model, data)).snapshot().z_u_true_m == pytest.approx(0.003)


def test_an_edited_robot_file_is_reloaded(tmp_path: Path) -> None:
    """The cache of built scenes is keyed by the file's stamp: an edit shows up."""
    robot = _toy(tmp_path)
    assert build_estop_model(EstopSceneParams(), robot).geom("g1").size[0] == 0.03
    robot.path.write_text(_toy_arm().replace('size="0.03"', 'size="0.035"'))
    assert build_estop_model(EstopSceneParams(), robot).geom("g1").size[0] == 0.035


# --- errors that name the element at fault --------------------------------------------------


def _error(robot: ArmFile) -> RobotModelError:
    with pytest.raises(RobotModelError) as info:
        build_estop_model(EstopSceneParams(), robot)
    return info.value


def test_unknown_joint_lists_the_valid_joints(file_robot: ArmFile) -> None:
    bad = ArmFile(file_robot.path, ("shoulder_pan", "elbw"), UR5E_FLANGE_SITE, UR5E_FT_SITE)
    e = _error(bad)
    assert e.field == "joints"
    assert str(e) == (f'{file_robot.path}: no <joint name="elbw"> (did you mean \'elbow\'?); '
                      "joints are shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3")


@pytest.mark.parametrize("field", ["flange_site", "ft_site"])
def test_unknown_site_lists_the_valid_sites(file_robot: ArmFile, field: str) -> None:
    sites = {"flange_site": UR5E_FLANGE_SITE, "ft_site": UR5E_FT_SITE, field: "nope"}
    e = _error(ArmFile(file_robot.path, UR5E_JOINT_NAMES, **sites))
    assert e.field == field
    if field == "ft_site":
        assert str(e) == (f'{file_robot.path}: no <site name="nope">; the file\'s sites are '
                          "flange, ft_sensor (or leave out the ft_sensor line: snapfit then "
                          "adds the sensor's site at the flange)")
    else:  # a flange may be a body too: both lists
        assert str(e) == (f"{file_robot.path}: no site or body named 'nope'; sites are flange, "
                          "ft_sensor; bodies are base, link1, link2, link3, link4, link5, "
                          "link6, tool")


def test_the_world_as_flange_says_no_joint_moves_it(file_robot: ArmFile) -> None:
    """'world' was refused as "no site or body named 'world'; ... bodies are world, ...":
    it is a body (MuJoCo's body 0), just not one the arm moves."""
    e = _error(ArmFile(file_robot.path, UR5E_JOINT_NAMES, "world", UR5E_FT_SITE))
    assert e.field == "flange_site"
    assert str(e) == (f"{file_robot.path}: 'world' is the world body, fixed in space (no joint "
                      "of the arm moves it), so it cannot be the flange; name a site or body "
                      "at the arm's end: candidate bodies are tool; sites are flange, ft_sensor")


def test_a_misspelt_flange_gets_a_did_you_mean(file_robot: ArmFile) -> None:
    e = _error(ArmFile(file_robot.path, UR5E_JOINT_NAMES, "flang", UR5E_FT_SITE))
    assert "no site or body named 'flang' (did you mean 'flange'?)" in str(e)


def test_a_flange_no_joint_moves_lists_the_candidates(tmp_path: Path) -> None:
    """A flange body above every hinge joint, the joints left to be found from it."""
    table = '<body name="table" pos="1 0 0"><geom type="box" size="0.1 0.1 0.1"/></body>'
    path = _write(tmp_path, _toy_arm(extra_body=table))
    e = _error(ArmFile(path, (), "table", "ft"))
    assert e.field == "joints"
    assert str(e) == (f"{path}: no hinge joint between the base and the flange 'table', so "
                      "the arm cannot move it; name a site or body at the arm's end "
                      "(candidate bodies: link2), or the joints (joints are j1, j2)")


def test_a_file_without_actuators_is_driven_by_the_impedance(tmp_path: Path) -> None:
    assert prepare_arm(_toy(tmp_path, actuators="")).drive == "impedance"


def test_torque_motors_are_driven_by_the_impedance(tmp_path: Path) -> None:
    arm = prepare_arm(_toy(tmp_path, actuators='<motor joint="j1"/><motor joint="j2"/>'))
    assert arm.drive == "impedance"


def test_servos_on_some_joints_only_are_refused(tmp_path: Path) -> None:
    e = _error(_toy(tmp_path, actuators='<motor name="m1" joint="j1"/>'
                                         '<position joint="j2" kp="10"/>'))
    assert e.field == "joints"
    assert "joints j2 have position servos and the others do not" in str(e)


def test_an_actuator_that_is_neither_servo_nor_motor_is_named(tmp_path: Path) -> None:
    e = _error(_toy(tmp_path, actuators='<velocity name="v1" joint="j1" kv="10"/>'
                                         '<position joint="j2" kp="10"/>'))
    assert e.field == "joints"
    assert ('<actuator name="v1"> on joint \'j1\' is not a position servo or a torque motor'
            in str(e))


def test_a_geared_position_servo_is_rejected(tmp_path: Path) -> None:
    e = _error(_toy(tmp_path, actuators='<position name="p1" joint="j1" kp="10" gear="2"/>'
                                         '<position joint="j2" kp="10"/>'))
    assert "has gear 2" in str(e)


def test_an_ft_site_that_moves_relative_to_the_flange_is_rejected(tmp_path: Path) -> None:
    e = _error(_toy(tmp_path, ft_site_body="link1"))
    assert e.field == "ft_site"
    assert "body 'link1', which moves relative to <site name=\"flange\"> (body 'link2')" in str(e)


def test_a_robot_element_with_a_scene_name_is_rejected(tmp_path: Path) -> None:
    e = _error(_toy(tmp_path, extra_body=f'<body name="{BOX_BODY}" pos="1 1 0"/>'))
    assert e.field == "mjcf"
    assert f'<body name="{BOX_BODY}"> has the name of one of the scene\'s bodies' in str(e)


def test_a_missing_or_broken_file_is_named(tmp_path: Path) -> None:
    missing = ArmFile(tmp_path / "none.xml", ("j1",), "flange", "ft")
    assert str(_error(missing)) == f"no MJCF file at {tmp_path / 'none.xml'}"
    broken = ArmFile(_write(tmp_path, "<mujoco><worldbody><bogus/></worldbody></mujoco>"),
                       ("j1",), "flange", "ft")
    e = _error(broken)
    assert e.field == "mjcf"
    assert str(e).startswith(f"{broken.path}: the arm file does not load:")
    assert "bogus" in str(e)


@pytest.mark.parametrize("from_file", [False, True])
def test_saved_scene_mjcf_compiles_to_the_same_model(tmp_path: Path, from_file: bool) -> None:
    """``estop_mjcf`` (the scene saved as one MJCF document) compiles to the built model."""
    robot = _ur5e_file(tmp_path) if from_file else None
    saved = mujoco.MjModel.from_xml_string(estop_mjcf(robot))
    built = build_estop_model(EstopSceneParams(), robot)
    assert (saved.nbody, saved.ngeom, saved.njnt, saved.nu, saved.nsensor) == (
        built.nbody, built.ngeom, built.njnt, built.nu, built.nsensor)
    assert np.allclose(saved.body_pos, built.body_pos)
    assert np.allclose(saved.body_mass, built.body_mass)
    assert np.allclose(saved.geom_size, built.geom_size)
    assert np.array_equal(saved.geom_contype, built.geom_contype)
    assert np.array_equal(saved.geom_conaffinity, built.geom_conaffinity)
    assert saved.opt.timestep == built.opt.timestep and saved.opt.impratio == built.opt.impratio


def test_a_file_mujoco_has_no_reader_for_says_which_files_are_arms(tmp_path: Path) -> None:
    """An .sdf (or any other suffix) got MuJoCo's 'could not find decoder' alone."""
    sdf = tmp_path / "arm.sdf"
    sdf.write_text("<sdf/>")
    e = _error(ArmFile(sdf, (), "tool"))
    assert "could not find decoder" in str(e)
    assert str(e).endswith("an arm file is MJCF (.xml) or URDF (.urdf), which MuJoCo reads by "
                           "that suffix")


def test_a_file_with_no_hinge_joint_is_no_arm_before_its_flange_is_looked_for(
        tmp_path: Path) -> None:
    """A plane's file in a task said its flange was missing (sites and bodies: none);
    `robot` said it has no hinge joint: both say the latter now."""
    plane = tmp_path / "plane.xml"
    plane.write_text('<mujoco><worldbody><geom type="plane" size="1 1 0.1"/></worldbody>'
                     '</mujoco>')
    e = _error(ArmFile(plane, (), "right_hand"))
    assert e.field == "mjcf"
    assert str(e) == (f"{plane}: no hinge joint: snapfit drives an arm by its hinge joints, "
                      "base to flange, and this file has none (not an arm?)")


def test_a_hinge_of_the_arm_left_out_of_the_joints_is_refused(file_robot: ArmFile) -> None:
    """The joints without wrist_3 passed (with a home given, check said ok) and the run
    timed out: the undriven wrist swung freely under the tool."""
    e = _error(ArmFile(file_robot.path, UR5E_JOINT_NAMES[:-1], UR5E_FLANGE_SITE, UR5E_FT_SITE))
    assert e.field == "joints"
    assert (f"{file_robot.path}: wrist_3 is a hinge between the base and the flange "
            f"'{UR5E_FLANGE_SITE}' and not in the robot's joints") in str(e)
