# The YAML twin of estop_button_ur_cell.task (assembly-run fmt estop_button_ur_cell.task --to
# yaml); the reasons for each retuned value are written as comments there.
task: estop_button_ur_cell
version: 1
description: Insert the switch into slot 3 and snap it home.

robot:
  model: ur5e
  interface: ur_e_series
  joints: [shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3]
  flange: flange
  ft_sensor: ft_sensor
  period: 2 ms
  latency: 4 ms
  limits:
    force: 60 N
    torque: 5 N m
    raw_force: 80 N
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
    preset: ur_e_series
    filter: 40 ms
    force_noise: 3.5 N
    torque_noise: 0.2 N m
    force_range: 50 N
    torque_range: 10 N m
    force_drift: 0.1 N/s
    torque_drift: 0.005 N m/s
    sample_period: 2 ms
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
      x: {position: 3.5 mm}
      y: {position: 18.5 mm}
      z: {position: 16 mm}
      phi: {position: 0 deg}
      theta: {position: 12 deg}
      psi: {position: 12 deg}
    until:
      - "abs(error(y)) < 0.3 mm and abs(error(z)) < 0.3 mm and abs(error(theta)) < 0.2 deg and abs(error(psi)) < 0.2 deg -> fast_z_search"
    timeout: 4 s -> failed

  fast_z_search:
    description: Down fast to just above where the box top may be.
    constraints:
      x: hold
      y: hold
      z: {velocity: -28 mm/s}    # under the impact cap for the 80 N raw_force limit
      phi: hold
      theta: hold
      psi: hold
    until:
      - "z < 9 mm -> slow_z_search"
      - "Fz > 8 N -> y_search"
    timeout: 2 s -> failed

  slow_z_search:
    description: Down slowly until the lowest corner touches the box top.
    constraints:
      x: hold
      y: hold
      z: {velocity: -15 mm/s}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "Fz > 5 N -> y_search"
    timeout: 3 s -> failed
    fail_if:
      - "travel(z) < -15 mm"
    on_failure: failed

  y_search:
    description: Slide in -y with the contact force held until the far slot wall.
    constraints:
      x: hold
      y: {velocity: -12 mm/s}
      z: {force: 3 N, gain: 1 mm/s/N}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "Fy > 5 N -> y_contact"
    timeout: 4 s -> failed
    fail_if:
      - "travel(y) < -25 mm"
    on_failure: failed

  y_contact:
    description: Hold the far-wall contact until the impact has died out.
    constraints:
      x: hold
      y: {force: 3 N, gain: 1 mm/s/N}
      z: {force: 3 N, gain: 1 mm/s/N}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "time_in_state > 0.15 s -> x_search"
    timeout: 1 s -> failed

  x_search:
    description: Slide in -x, pressed into the far wall, until the side wall.
    constraints:
      x: {velocity: -8 mm/s}
      y: {force: 3 N, gain: 1 mm/s/N}
      z: {force: 3 N, gain: 1 mm/s/N}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "Fx > 5 N -> rotate_theta"
    timeout: 3 s -> failed
    fail_if:
      - "travel(x) < -12 mm"
    on_failure: failed

  rotate_theta:
    description: Level the switch about y, pressed into the slot corner.
    constraints:
      x: {force: 3 N, gain: 1 mm/s/N}
      y: {force: 3 N, gain: 1 mm/s/N}
      z: {force: 3 N, gain: 1 mm/s/N}
      phi: hold
      theta: {velocity: -15 deg/s}
      psi: hold
    until:
      - "theta < 0.2 deg -> rotate_psi"
    timeout: 3 s -> failed

  rotate_psi:
    description: Level the switch about x until it drops into the opening.
    constraints:
      x: {force: 3 N, gain: 1 mm/s/N}
      y: {force: 3 N, gain: 1 mm/s/N}
      z: {force: 3 N, gain: 1 mm/s/N}
      phi: hold
      theta: {position: 0 deg}
      psi: {velocity: -15 deg/s}
    until:
      - "psi < 0.2 deg -> push"
    timeout: 3 s -> failed

  push:
    description: Push down with 20 N until the snap.
    constraints:
      x: {force: 0 N, gain: 1 mm/s/N}
      y: {force: 0 N, gain: 1 mm/s/N}
      z: {force: 20 N, gain: 1 mm/s/N}
      phi: {force: 0 N m}
      theta: {position: 0 deg}
      psi: {force: 0.1 N m, gain: 5 deg/s/(N m)}
    until:
      - "snap(Fz, 5 N, 40 ms) -> seat"
    timeout: 3 s -> failed

  seat:
    description: Keep the 20 N until the switch sits on its seat.
    constraints:
      x: {force: 0 N, gain: 1 mm/s/N}
      y: {force: 0 N, gain: 1 mm/s/N}
      z: {force: 20 N, gain: 1 mm/s/N}
      phi: {force: 0 N m}
      theta: {position: 0 deg}
      psi: {force: 0.1 N m, gain: 5 deg/s/(N m)}
    until:
      - "time_in_state > 0.15 s -> lift"
    timeout: 1 s -> failed

  lift:
    description: Pull up gently; a latched switch holds the tool back.
    constraints:
      x: hold
      y: hold
      z: {velocity: 5 mm/s}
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
    description: Push the latched switch back onto its seat.
    constraints:
      x: hold
      y: hold
      z: {force: 5 N, gain: 1 mm/s/N}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "time_in_state > 0.25 s -> done"
    timeout: 1 s -> failed
