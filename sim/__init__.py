"""MuJoCo simulation for snapfit: the UR5e-class arm (or an MJCF arm named by file), the
e-stop and peg-in-hole scenes, the simulated robot (the runtime's ``Robot`` protocol), ground
truth and uncertainty sampling."""

from sim.arm import ArmFile
from sim.contact_peak import ContactPeak
from sim.errors import RobotModelError, SimDivergedError, SimError
from sim.estop_model import build_estop_model, estop_mjcf
from sim.estop_scene import CONTACT_STIFFNESS_N_M as ESTOP_CONTACT_STIFFNESS_N_M
from sim.estop_scene import (
    ESTOP_HOME_Q,
    ESTOP_HOME_Q_BY_SLOT,
    N_SLOTS,
    SEAT_DEPTH_M,
    SLOT_CHAMFER_M,
    SLOT_OPENING_X_M,
    SLOT_OPENING_Y_M,
    SLOT_PITCH_M,
    SWITCH_HEIGHT_M,
    SWITCH_SIZE_X_M,
    SWITCH_SIZE_Y_M,
    TOOL_LENGTH_NOMINAL_M,
    EstopSceneParams,
    nominal_frames,
)
from sim.estop_scene import TOOL_BODY as ESTOP_TOOL_BODY
from sim.ft_sensor import FtSensorParams
from sim.peg_contacts import STATES as PEG_CONTACT_STATES
from sim.peg_contacts import ContactState
from sim.peg_scene import PEG_HOME_Q, PegSceneParams, build_peg_model, check_dimensions
from sim.peg_scene import TOOL_BODY as PEG_TOOL_BODY
from sim.peg_scene import nominal_frames as peg_nominal_frames
from sim.peg_truth import PegTruth, PegTruthSnapshot
from sim.robot import MujocoRobot
from sim.simulation import MujocoSim
from sim.truth import SimTruth, SnapClock, TruthRecordingRobot, TruthSnapshot
from sim.uncertainty import sample_uncertainties
from sim.ur5e import (
    UR5E_FLANGE_SITE,
    UR5E_FT_SITE,
    UR5E_JOINT_NAMES,
    UR5E_MAX_JOINT_SPEED_RAD_S,
    build_ur5e_model,
)

__all__ = [
    "ESTOP_CONTACT_STIFFNESS_N_M",
    "ESTOP_HOME_Q",
    "ESTOP_HOME_Q_BY_SLOT",
    "ESTOP_TOOL_BODY",
    "N_SLOTS",
    "PEG_CONTACT_STATES",
    "PEG_HOME_Q",
    "PEG_TOOL_BODY",
    "SEAT_DEPTH_M",
    "SLOT_CHAMFER_M",
    "SLOT_OPENING_X_M",
    "SLOT_OPENING_Y_M",
    "SLOT_PITCH_M",
    "SWITCH_HEIGHT_M",
    "SWITCH_SIZE_X_M",
    "SWITCH_SIZE_Y_M",
    "TOOL_LENGTH_NOMINAL_M",
    "UR5E_FLANGE_SITE",
    "UR5E_FT_SITE",
    "UR5E_JOINT_NAMES",
    "UR5E_MAX_JOINT_SPEED_RAD_S",
    "ArmFile",
    "ContactPeak",
    "ContactState",
    "EstopSceneParams",
    "FtSensorParams",
    "MujocoRobot",
    "MujocoSim",
    "PegSceneParams",
    "PegTruth",
    "PegTruthSnapshot",
    "RobotModelError",
    "SimDivergedError",
    "SimError",
    "SimTruth",
    "SnapClock",
    "TruthRecordingRobot",
    "TruthSnapshot",
    "build_estop_model",
    "build_peg_model",
    "build_ur5e_model",
    "check_dimensions",
    "estop_mjcf",
    "nominal_frames",
    "peg_nominal_frames",
    "sample_uncertainties",
]
