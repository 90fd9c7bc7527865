# mistake: a state that no transition leads to (a warning)
task: base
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
      z: {position: 25 mm}
      phi: hold
      theta: hold
      psi: {position: 10 deg}
    until:
      - "abs(error(z)) < 0.5 mm -> search"
    timeout: 4 s -> failed
  spare:
    constraints: {x: hold, y: hold, phi: hold, theta: hold, psi: hold, z: hold}
    timeout: 1 s -> failed
  search:
    constraints:
      x: hold
      y: hold
      z: {velocity: -8 mm/s}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "Fz > 4 N -> done"
    fail_if:
      - "travel(z) < -15 mm"
    on_failure: failed
    timeout: 3 s -> failed
