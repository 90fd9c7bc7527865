# Snap a switch into slot 3 of an emergency-stop button box.
#
# The Lund method (Stolt et al., ICRA 2011): a kinematic chain from the slot to the
# robot's flange defines six feature coordinates; every state of the machine below says,
# for each of them, whether it is held in position, moved at a velocity, or controlled
# in force. Contact, once made, is kept by force control, so the box may sit a few
# millimetres away from where we think it is.
task: estop_button
version: 1
description: Insert the switch into slot 3 and snap it home.

# The values several states share, named once; a run may override one
# (assembly-run run tasks/estop_button.yaml --param contact_force=4N).
params:
  contact_force: 3 N            # pressed into a face the switch has found
  contact_gain: 1 mm/s/N        # the gain of every force-controlled translation
  level_speed: 15 deg/s         # how fast the switch is levelled about y and x
  push_force: 20 N              # pushes the switch past the latch
  lean_torque: 0.1 N m          # leans the pushed switch towards the hook side

robot:
  model: ur5e                   # the built-in UR5e-class arm
  joints: [shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3]
  flange: flange                # site at the tool flange (o2)
  ft_sensor: ft_sensor          # site of the wrist force/torque sensor
  period: 1 ms          # 1 kHz, like a KUKA FRI or Franka FCI cell
  limits:                       # the run stops the robot past any of these
    force: 60 N
    torque: 5 N m
    # The limits above watch the filtered (10 ms) wrench; these watch the per-tick one.
    # The switch's snap onto its seat is a short impact: over 20 seeds its unfiltered
    # peak was 54-93 N (median 72 N) while the filtered peak stayed under 28 N. Twice the
    # filtered limit, as ISO/TS 15066 allows transient contact twice the quasi-static force.
    raw_force: 120 N
    raw_torque: 10 N m
    joint_speed: 60 deg/s

scene:
  name: estop_box
  params:
    slot: 3                     # which of the five slots the switch goes into
  uncertainties:                # sampled per episode from the seed
    box_x: {uniform: [-3 mm, 3 mm]}
    box_y: {uniform: [-3 mm, 3 mm]}
    box_yaw: {uniform: [-2 deg, 2 deg]}
    z_u: {uniform: [-5 mm, 5 mm]}     # error of the grasp: switch tip to flange
  sensor:
    filter: 10 ms        # moving average, like a real F/T sensor's filter
    force_noise: 0.05 N
    torque_noise: 0.002 N m

frames:
  slot: {scene: slot}           # o1: the slot opening, NOMINAL pose, z up
  flange: {robot: flange}       # o2: the robot's flange

chains:
  switch:                       # slot -> above_slot -> switch_tip -> flange
    o1: slot
    f1: above_slot
    f2: switch_tip
    o2: flange
    o1_f1:                      # where the switch tip is, in slot axes
      - translate: {x: x, y: y, z: z}
    f1_f2:                      # how it is turned: tool pointing down, then ZYX angles
      - fixed: {rpy: [180 deg, 0 deg, 0 deg]}
      - rotate_zyx: [phi, theta, psi]
    f2_o2:                      # from the switch tip up to the flange
      - fixed: {xyz: [0 mm, 0 mm, -100 mm]}
      - translate: {z: -z_u}    # the grasp error we do not know
        uncertain: true

outputs: [x, y, z, phi, theta, psi]

defaults:                       # gains used where a constraint names none
  position_gain: 8 /s
  force_gain: 0.5 mm/s/N
  torque_gain: 20 deg/s/(N m)

initial: approach
final:
  done: success
  failed: failure

states:
  # 1 start: above the box, beside the slot on its +y side, the switch tilted so that one
  # corner (towards -y and -x) hangs lowest. That corner goes into the slot first. It
  # searches towards the -y wall: the +y edge has the keyway for the switch's ridge, whose
  # notch would catch the corner. x = 5.5 mm puts that corner 6.5 mm inside the opening's -x
  # edge, so it still drops in with the box 5 mm further in +x than declared.
  approach:
    description: Go above the box, beside the slot, the switch tilted corner-first.
    constraints:
      x: {position: 5.5 mm}
      y: {position: 18.5 mm}
      z: {position: 16 mm}
      phi: {position: 0 deg}
      theta: {position: 12 deg}
      psi: {position: 12 deg}
    until:
      - "abs(error(y)) < 0.3 mm and abs(error(z)) < 0.3 mm and abs(error(theta)) < 0.2 deg and abs(error(psi)) < 0.2 deg -> fast_z_search"
    timeout: 4 s -> failed

  # 2 fast z search: down quickly while contact cannot happen yet. The lowest corner meets
  # the box top at z = 4 mm + z_u: the declared grasp error is at most 5 mm, and stopping at
  # z = 13 mm keeps an 8 mm error clear too (at -40 mm/s, a contact here can pass the raw
  # force limit). A grasp further off than that touches here; the grasp is estimated next
  # either way, and the slow search's travel allows for a guess 10 mm too long.
  fast_z_search:
    description: Down fast to just above where the box top may be.
    constraints:
      x: hold
      y: hold
      z: {velocity: -40 mm/s}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "z < 13 mm -> slow_z_search"
      - "Fz > 5 N -> level_on_top"
    timeout: 2 s -> failed

  # 2.5 slow z search: a guarded move onto the box top in front of the slot.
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
      - "Fz > 3 N -> level_on_top"
    fail_if:
      - "travel(z) < -25 mm"
    on_failure: failed
    timeout: 3 s -> failed

  # 2.6 estimate the grasp (docs/tutorial.md, section 4.5). Level the switch about y on
  # the box top, so that its bottom edge along x rests on it: a hinge on the tip's own
  # plane. Turning about x then pivots on that edge, and the flange's sideways velocity
  # tells the estimator how far the tip is from the flange. The 8 N hold the edge by
  # friction; y yields to the sideways force instead of dragging the edge.
  level_on_top:
    description: Level the switch about y, its bottom edge resting on the box top.
    constraints:
      x: hold
      y: {force: 0 N, gain: 3 mm/s/N}
      z: {force: 8 N, gain: contact_gain}
      phi: hold
      theta: {velocity: -20 deg/s}
      psi: hold
    until:
      - "theta < 0.2 deg -> start_turn"
    timeout: 3 s -> failed

  # The first 0.15 s of the turn: the arm takes up the rate (the estimator stays out).
  start_turn:
    description: Start turning about x on the resting edge.
    constraints:
      x: hold
      y: {force: 0 N, gain: 3 mm/s/N}
      z: {force: 8 N, gain: contact_gain}
      phi: hold
      theta: hold
      psi: {velocity: -10 deg/s}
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
      psi: {velocity: -10 deg/s}
    until:
      - "psi < 5 deg -> tilt_back"
    timeout: 2 s -> failed

  # Back to the corner-first tilt, with the light force of the y search, and on only when
  # the re-tilt's sideways force has died out (or the y search would stop at once).
  tilt_back:
    description: Tilt the switch back corner-first on the box top.
    constraints:
      x: hold
      y: {force: 0 N, gain: 3 mm/s/N}
      z: {force: contact_force, gain: contact_gain}
      phi: hold
      theta: {position: 12 deg}
      psi: {position: 12 deg}
    until:
      - "abs(error(theta)) < 0.3 deg and abs(error(psi)) < 0.3 deg and abs(Fy) < 1 N -> y_search"
    timeout: 2 s -> failed

  # 3 y search: slide towards the slot keeping 3 N on the box top. The corner drops into
  # the opening and stops at its far (-y) wall: about 15 mm on, 25 mm with the box 5 mm
  # further in -y than declared and turned.
  y_search:
    description: Slide in -y with the contact force held until the far slot wall.
    constraints:
      x: hold
      y: {velocity: -12 mm/s}
      z: {force: contact_force, gain: contact_gain}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "Fy > 3 N -> y_contact"
    fail_if:
      - "travel(y) < -32 mm"
    on_failure: failed
    timeout: 4 s -> failed

  # 3.5 hold the new contact a moment: hitting the wall overshoots to about 9 N, whose
  # friction alone is close to the x search's 3 N guard.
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
      - "time_in_state > 0.15 s -> x_search"
    timeout: 1 s -> failed

  # 4 x search: keep pressing on the far wall and the floor, move in -x to the side wall
  # (about 9 mm on; 14 mm with the box 5 mm off in -x).
  x_search:
    description: Slide in -x, pressed into the far wall, until the side wall.
    constraints:
      x: {velocity: -8 mm/s}
      y: {force: contact_force, gain: contact_gain}
      z: {force: contact_force, gain: contact_gain}
      phi: hold
      theta: hold
      psi: hold
    until:
      - "Fx > 3 N -> rotate_theta"
    fail_if:
      - "travel(x) < -16 mm"
    on_failure: failed
    timeout: 3 s -> failed

  # 5 rotate to make contact on the opposite side: level the switch about y while the
  # forces keep it in the corner of the opening. phi (the yaw about the slot's z) is
  # torque-controlled to zero ('force phi 0 N m', not 'free phi'): as the switch's faces
  # meet the opening's walls, they turn it to the box's true yaw, which the task does not
  # know (held at 0, a yaw beyond 3 deg jammed it).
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
    timeout: 3 s -> failed

  # 6 rotate until the switch falls into the slot: level it about x too, phi still at zero torque.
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
      - "psi < 0.2 deg -> push"
    timeout: 3 s -> failed

  # 7 push down: z force to 20 N, the psi torque held, until the latch snaps. The torque
  # leans the switch towards the hook side (+y). The paper used 1 N m on its switch; on this
  # 14 mm wide one 1 N m wedges it in the guide (measured: 0 of 20 seeds really seated,
  # while the wedge's stick-slip mimics a snap), so 0.1 N m.
  # The snap is the learned test (docs/learning.md): the last 16 ms of Fz and Mpsi against
  # the Gaussian of 20 true snaps, remade by `assembly-run learn snap`; the path is taken
  # from this file's folder. The lift's pull test below is the second piece of evidence.
  # A snap the model does not know (a box turned by more than 3 deg: README.md's robustness
  # figure) still leaves the switch on its seat: after 2 s of pushing (the snap comes at about
  # 1.1 s) the seat depth by position goes on to the same lift and reseat checks. A wedged
  # switch never gets there (README.md: 40/40 wedges fail), so it times out.
  push:
    description: Push down with 20 N until the snap.
    constraints:
      x: {force: 0 N, gain: contact_gain}
      y: {force: 0 N, gain: contact_gain}
      z: {force: push_force, gain: contact_gain}
      phi: {force: 0 N m}
      theta: {position: 0 deg}
      psi: {force: lean_torque}
    until:
      - 'snap(model="models/snap.json") -> seat'
      - "time_in_state > 2 s and abs(z + 26 mm) < 1 mm -> seat"  # seated by position
    timeout: 3 s -> failed

  # 7.5 keep pushing a moment: past the snap the switch still has to reach its seat.
  seat:
    description: Keep the 20 N until the switch sits on its seat.
    constraints:
      x: {force: 0 N, gain: contact_gain}
      y: {force: 0 N, gain: contact_gain}
      z: {force: push_force, gain: contact_gain}
      phi: {force: 0 N m}
      theta: {position: 0 deg}
      psi: {force: lean_torque}
    until:
      - "time_in_state > 0.15 s -> lift"
    timeout: 1 s -> failed

  # 8 lift to show the result. The tool holds the switch rigidly, so lifting pulls against
  # the latch: if the hook has caught the switch, the pull shows as a downward force.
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
    fail_if:
      - "travel(z) > 4 mm"        # came up freely: the latch did not catch
    on_failure: failed
    timeout: 1.5 s -> failed

  # Leave the switch sitting on its seat, as a released switch would. Success means
  # seated: with the grasp estimate in the chain, z is the switch bottom's depth, so the
  # task checks it by position as well as the snap by force (lift). The seat is 26 mm
  # below the slot's top; 1 mm is the simulator's own "seated" tolerance, and the estimate
  # is good to about 0.3 mm.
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
      - "time_in_state > 0.25 s and abs(z + 26 mm) < 1 mm -> done"
      - "time_in_state > 0.25 s -> failed"
    timeout: 1 s -> failed

# The grasp offset z_u, estimated while the switch turns about its x axis on its resting
# edge (the scalar Kalman filter of docs/language.md, "Estimators"); its estimate is the
# z_u the chain uses from then on.
estimators:
  grasp:
    coordinate: z_u
    process_noise: 0.001 mm     # z_u does not move: a small random walk per tick
    measurement_noise: 2 mm/s   # the sideways velocity's scatter under force control
    initial: 0 mm
    initial_std: 3 mm           # z_u is uniform in +-5 mm: std 2.9 mm
    states: [estimate_grasp]
