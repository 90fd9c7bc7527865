# mistake: the same exit condition twice in one state
task: base
params: {contact_gain: 0.5 mm/s/N}
robot:
  joints: [shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3]
  flange: flange
  ft_sensor: ft_sensor
  period: 1 ms
  limits: {force: 60 N, torque: 5 N m, joint_speed: 60 deg/s}
scene:
  name: estop_box
  uncertainties:
    z_u: {uniform: [-5 mm, 5 mm]}
  sensor: {filter: 10 ms}
frames:
  slot: {scene: slot}
  flange: {robot: flange}
chains:
  switch:
    o1: slot
    f1: above_slot
    f2: switch_tip
    o2: flange
    o1_f1:
      - translate: {x: x, y: y, z: z}
    f1_f2:
      - rotate_zyx: [phi, theta, psi]
    f2_o2:
      - translate: {z: -z_u}
        uncertain: true
outputs: [x, y, z, phi, theta, psi]
defaults: {position_gain: 8 /s, force_gain: 0.5 mm/s/N, torque_gain: 20 deg/s/(N m)}
initial: approach
final: {done: success, failed: failure}
states:
  approach:
    constraints:
      x: hold
      y: hold
      z: {force: 8 N, gain: contact_gain}
      phi: hold
      theta: hold
      psi: {position: 10 deg}
    until:
      - "time_in_state > 1 s -> search"
    timeout: 4 s -> failed
  search:
    constraints:
      x: hold
      y: hold
      z: {force: 8 N, gain: contact_gain}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "time_in_state > 1 s -> press"
      - "time_in_state > 1 s -> done"
    timeout: 3 s -> failed
  press:
    constraints:
      x: hold
      y: hold
      z: {force: 12 N, gain: contact_gain}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "time_in_state > 1 s -> done"
    timeout: 3 s -> failed
