# mistake: the first key of a mapping indented less than the keys after it
task: base
robot:
  joints: [j1, j2, j3, j4, j5, j6]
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
      z: {position: 25 mm}
      psi: {position: 10 deg}
    until:
      - "abs(error(z)) < 0.5 mm -> search"
    timeout: 4 s -> failed
  search:
    constraints:
     z: {velocity: -8 mm/s}
      psi: hold
      x: hold
    until:
      - "Fz > 4 N -> done"
    fail_if:
      - "travel(z) < -15 mm"
    on_failure: failed
    timeout: 3 s -> failed
