# The YAML twin of estop_button_fast.task, GENERATED with it by
#   assembly-run learn approach --from /tmp/estop_plain/estop_button_fast_plain-sweep-20261225-085212 --out tasks/models/approach.json --k-sigma 2 --speed-factor 3 --effective-mass 4 --search slow_z_search --search y_search --search x_search --search drop --task /tmp/estop_plain/estop_button_fast_plain.task --write-task tasks/estop_button_fast.task --write-yaml tasks/estop_button_fast.yaml  # run in /work/main
# do not edit; remake both together.
task: estop_button_fast
version: 1
description: 'Insert the switch into slot 3 and snap it home: the fast design (docs/approach.md).'

params:
  contact_force: 3 N
  contact_gain: 1.5 mm/s/N
  level_speed: 45 deg/s
  push_force: 20 N
  push_gain: 1 mm/s/N
  lean_torque: 0.1 N m

robot:
  model: ur5e
  joints: [shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3]
  flange: flange
  ft_sensor: ft_sensor
  period: 1 ms
  latency: 0 s
  limits:
    force: 60 N
    torque: 5 N m
    raw_force: 120 N
    raw_torque: 10 N m
    joint_speed: 60 deg/s

scene:
  name: estop_box
  params:
    slot: 3
  uncertainties:
    box_x: {uniform: [-3 mm, 3 mm]}
    box_y: {uniform: [-3 mm, 3 mm]}
    box_yaw: {uniform: [-2 deg, 2 deg]}
    z_u: {uniform: [-5 mm, 5 mm]}
  sensor:
    filter: 10 ms
    force_noise: 0.05 N
    torque_noise: 0.002 N m
    force_drift: 0 N/s
    torque_drift: 0 N m/s
    sample_period: 1 ms
    latency: 0 s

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
      - fixed: {rpy: [180 deg, 0 deg, 0 deg]}
      - rotate_zyx: [phi, theta, psi]
    f2_o2:
      - fixed: {xyz: [0 mm, 0 mm, -100 mm]}
      - translate: {z: -z_u}
        uncertain: true

outputs: [x, y, z, phi, theta, psi]

defaults:
  position_gain: 8 /s
  force_gain: 0.5 mm/s/N
  torque_gain: 20 deg/s/(N m)
  damping: 0.0001

initial: approach

final:
  done: success
  failed: failure

states:
  approach:
    description: Go above the box, beside the slot, the switch tilted corner-first.
    constraints:
      x: {position: 5.5 mm, gain: 32 /s}
      y: {position: 18.5 mm, gain: 32 /s}
      z: {position: 13 mm, gain: 32 /s}
      phi: {position: 0 deg, gain: 32 /s}
      theta: {position: 12 deg, gain: 32 /s}
      psi: {position: 12 deg, gain: 32 /s}
    until:
      - "abs(error(y)) < 0.3 mm and abs(error(z)) < 0.3 mm and abs(error(theta)) < 0.2 deg and abs(error(psi)) < 0.2 deg -> slow_z_search"
    timeout: 4 s -> failed

  slow_z_search:
    description: Down slowly until the lowest corner touches the box top.
    constraints:
      x: hold
      y: hold
      z: {velocity: -18 mm/s, profile: models/approach.json}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "Fz > 3 N -> level_on_top"
    timeout: 3 s -> failed
    fail_if:
      - "travel(z) < -25 mm"
    on_failure: failed

  level_on_top:
    description: Level the switch about y, its bottom edge resting on the box top.
    constraints:
      x: hold
      y: {force: 0 N, gain: 3 mm/s/N}
      z: {force: 8 N, gain: contact_gain}
      phi: hold
      theta: {velocity: -60 deg/s}
      psi: hold
    until:
      - "theta < 0.2 deg -> start_turn"
    timeout: 1 s -> failed

  start_turn:
    description: Start turning about x on the resting edge.
    constraints:
      x: hold
      y: {force: 0 N, gain: 3 mm/s/N}
      z: {force: 8 N, gain: contact_gain}
      phi: hold
      theta: hold
      psi: {velocity: -15 deg/s}
    until:
      - "time_in_state > 0.15 s -> estimate_grasp"
    timeout: 1 s -> failed

  estimate_grasp:
    description: Turn about x on the resting edge; the estimator reads the flange.
    constraints:
      x: hold
      y: {force: 0 N, gain: 3 mm/s/N}
      z: {force: 8 N, gain: contact_gain}
      phi: hold
      theta: hold
      psi: {velocity: -15 deg/s}
    until:
      - "psi < 5 deg -> tilt_back"
    timeout: 2 s -> failed

  tilt_back:
    description: Tilt the switch back corner-first on the box top.
    constraints:
      x: hold
      y: {force: 0 N, gain: 3 mm/s/N}
      z: {force: contact_force, gain: contact_gain}
      phi: hold
      theta: {position: 8 deg, gain: 32 /s}
      psi: {position: 8 deg, gain: 32 /s}
    until:
      - "abs(error(theta)) < 0.3 deg and abs(error(psi)) < 0.3 deg and abs(Fy) < 1 N -> y_search"
    timeout: 2 s -> failed

  y_search:
    description: Slide in -y with the contact force held until the far slot wall.
    constraints:
      x: hold
      y: {velocity: -12 mm/s, profile: models/approach.json}
      z: {force: contact_force, gain: contact_gain}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "Fy > 3 N -> y_contact"
    timeout: 4 s -> failed
    fail_if:
      - "travel(y) < -32 mm"
    on_failure: failed

  y_contact:
    description: Hold the far-wall contact until the impact has died out.
    constraints:
      x: hold
      y: {force: contact_force, gain: contact_gain}
      z: {force: contact_force, gain: contact_gain}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "time_in_state > 0.1 s -> x_search"
    timeout: 1 s -> failed

  x_search:
    description: Slide in -x, pressed into the far wall, until the side wall.
    constraints:
      x: {velocity: -16 mm/s}
      y: {force: contact_force, gain: contact_gain}
      z: {force: contact_force, gain: contact_gain}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "Fx > 3 N -> rotate_theta"
    timeout: 3 s -> failed
    fail_if:
      - "travel(x) < -16 mm"
    on_failure: failed

  rotate_theta:
    description: Level the switch about y, pressed into the slot corner.
    constraints:
      x: {force: contact_force, gain: contact_gain}
      y: {force: contact_force, gain: contact_gain}
      z: {force: contact_force, gain: contact_gain}
      phi: {force: 0 N m}
      theta: {velocity: -level_speed}
      psi: hold
    until:
      - "theta < 0.2 deg -> rotate_psi"
    timeout: 1 s -> failed

  rotate_psi:
    description: Level the switch about x until it drops into the opening.
    constraints:
      x: {force: contact_force, gain: contact_gain}
      y: {force: contact_force, gain: contact_gain}
      z: {force: contact_force, gain: contact_gain}
      phi: {force: 0 N m}
      theta: {position: 0 deg}
      psi: {velocity: -level_speed}
    until:
      - "psi < 0.2 deg -> enter"
    timeout: 3 s -> failed

  enter:
    description: Press the switch past the opening's rim, where it rests after the rotation.
    constraints:
      x: {force: 0 N, gain: contact_gain}
      y: {force: 0 N, gain: contact_gain}
      z: {force: push_force, gain: push_gain}
      phi: {force: 0 N m}
      theta: {position: 0 deg}
      psi: {force: lean_torque}
    until:
      - "travel(z) < -2.5 mm -> drop"
    timeout: 1 s -> failed

  drop:
    description: Down through the opening, yielding in x, y and phi, until it meets the latch.
    constraints:
      x: {force: 0 N, gain: contact_gain}
      y: {force: 0 N, gain: contact_gain}
      z: {velocity: -30 mm/s, profile: models/approach.json}
      phi: {force: 0 N m}
      theta: {position: 0 deg}
      psi: {force: lean_torque}
    until:
      - "Fz > 3 N -> push"
    timeout: 3 s -> failed
    fail_if:
      - "travel(z) < -30 mm"
    on_failure: failed

  push:
    description: Push down with 20 N until the snap.
    constraints:
      x: {force: 0 N, gain: contact_gain}
      y: {force: 0 N, gain: contact_gain}
      z: {force: push_force, gain: push_gain}
      phi: {force: 0 N m}
      theta: {position: 0 deg}
      psi: {force: lean_torque}
    until:
      - "snap(model=\"models/snap.json\") -> seat"
      - "time_in_state > 0.4 s and abs(z + 26 mm) < 1 mm -> seat"
    timeout: 3 s -> failed

  seat:
    description: Keep the 20 N until the switch sits on its seat.
    constraints:
      x: {force: 0 N, gain: contact_gain}
      y: {force: 0 N, gain: contact_gain}
      z: {force: push_force, gain: push_gain}
      phi: {force: 0 N m}
      theta: {position: 0 deg}
      psi: {force: lean_torque}
    until:
      - "time_in_state > 0.05 s -> lift"
    timeout: 1 s -> failed

  lift:
    description: Pull up gently; a latched switch holds the tool back.
    constraints:
      x: hold
      y: hold
      z: {velocity: 30 mm/s}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "Fz < -5 N -> reseat"
    timeout: 1.5 s -> failed
    fail_if:
      - "travel(z) > 4 mm"
    on_failure: failed

  reseat:
    description: Push the latched switch back onto its seat; check its depth.
    constraints:
      x: hold
      y: hold
      z: {force: 5 N, gain: contact_gain}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "time_in_state > 0.2 s and abs(z + 26 mm) < 1 mm -> done"
      - "time_in_state > 0.2 s -> failed"
    timeout: 1 s -> failed

estimators:
  grasp:
    coordinate: z_u
    process_noise: 0.001 mm
    measurement_noise: 2 mm/s
    initial: 0 mm
    initial_std: 3 mm
    states: [estimate_grasp]
