# The YAML twin of peg_downward.task (assembly-run fmt peg_downward.task --to yaml); the
# reasons for each retuned value are written as comments there.
task: peg_downward
version: 1
description: 'From above the hole, one Downward step: 5 mm down, compliant, then rest.'

params:
  drive_force: 12 N
  stop_force: 10 N
  stop_moment: 1 N m
  down_step: 5 mm

robot:
  model: ur5e
  joints: [shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3]
  flange: flange
  ft_sensor: ft_sensor
  period: 1 ms
  latency: 0 s
  limits:
    force: 40 N
    torque: 5 N m
    joint_speed: 60 deg/s

scene:
  name: peg_in_hole
  params:
    peg_diameter_mm: 10
    clearance_mm: 0.4
    depth_mm: 10
    chamfer_mm: 0.5
  uncertainties:
    part_y: {uniform: [-2 mm, 2 mm]}
    part_z: {uniform: [-0.5 mm, 0.5 mm]}
    part_theta: {uniform: [-1 deg, 1 deg]}
  sensor:
    filter: 10 ms
    force_noise: 0.05 N
    torque_noise: 0.002 N m
    force_drift: 0 N/s
    torque_drift: 0 N m/s
    sample_period: 1 ms
    latency: 0 s

frames:
  hole: {scene: hole}
  flange: {robot: flange}

chains:
  peg:
    o1: hole
    f1: above_hole
    f2: peg_tip
    o2: flange
    o1_f1:
      - translate: {x: x, y: y, z: z}
    f1_f2:
      - fixed: {rpy: [180 deg, 0 deg, 0 deg]}
      - rotate_zyx: [phi, psi, theta]
    f2_o2:
      - fixed: {xyz: [0 mm, 0 mm, -100 mm]}

outputs: [x, y, z, phi, psi, theta]

defaults:
  position_gain: 8 /s
  force_gain: 0.5 mm/s/N
  torque_gain: 20 deg/s/(N m)
  damping: 0.0001

initial: approach

final:
  done: success
  failed: failure

elements:
  Downward:
    description: 'Downward: 5 mm down, y and theta compliant, until the step or a threshold.'
    constraints:
      x: hold
      y: {compliant: {stiffness: 0.01 N/m, gain: 0.5 mm/s/N}}
      z: {force: drive_force, gain: 1 mm/s/N}
      phi: hold
      psi: hold
      theta: {compliant: {stiffness: 5729.5779513082325 N m/rad, gain: 0.02 deg/s/(N m)}}
    step: {z: -down_step}
    stop:
      - "Fz > stop_force"
      - "abs(Fy) > stop_force"
      - "abs(Mtheta) > stop_moment"

states:
  approach:
    description: 'Go to S0: above the nominal hole centre, the peg upright.'
    constraints:
      x: {position: 0 mm}
      y: {position: 0 mm}
      z: {position: 2 mm}
      phi: {position: 0 deg}
      psi: {position: 0 deg}
      theta: {position: 0 deg}
    until:
      - "abs(error(y)) < 0.05 mm and abs(error(z)) < 0.05 mm and abs(error(theta)) < 0.05 deg -> settle"
    timeout: 4 s -> failed

  settle:
    description: Hold S0 a moment.
    constraints:
      x: hold
      y: hold
      z: hold
      phi: hold
      psi: hold
      theta: hold
    until:
      - "time_in_state > 0.2 s -> downward"
    timeout: 1 s -> failed

  downward:
    description: Downward from S0.
    run: Downward -> rest
    timeout: 3 s -> failed

  rest:
    description: Hold where Downward stopped, until the contacts settle.
    constraints:
      x: hold
      y: hold
      z: hold
      phi: hold
      psi: hold
      theta: hold
    until:
      - "time_in_state > 0.5 s -> done"
    timeout: 1 s -> failed
