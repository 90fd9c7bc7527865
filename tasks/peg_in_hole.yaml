# The YAML twin of peg_in_hole.task (assembly-run fmt tasks/peg_in_hole.task --to yaml); the
# reasons for each value, and the commands that remake the tree, are comments there.
task: peg_in_hole
version: 1
description: From above the hole, a designed task sequence tree of five task elements, until the peg is in.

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
    raw_force: 60 N
    joint_speed: 60 deg/s

scene:
  name: peg_in_hole
  params:
    peg_diameter_mm: 10
    clearance_mm: 0.4
    depth_mm: 6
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
  Left:
    description: 'Left: slide 5 mm in -y, y force-controlled to 5 N.'
    constraints:
      x: hold
      y: {force: 5 N, gain: 1 mm/s/N}
      z: {force: 2 N, gain: 1 mm/s/N}
      phi: hold
      psi: hold
      theta: {compliant: {stiffness: 5729.5779513082325 N m/rad, gain: 0.02 deg/s/(N m)}}
    step: {y: -5 mm}
    stop:
      - "Fz > 10 N"
      - "abs(Fy) > 10 N"
      - "abs(Mtheta) > 1 N m"
      - "time_in_state > 1.5 s"
  Right:
    description: 'Right: slide 5 mm in +y, y force-controlled to 5 N.'
    constraints:
      x: hold
      y: {force: -5 N, gain: 1 mm/s/N}
      z: {force: 2 N, gain: 1 mm/s/N}
      phi: hold
      psi: hold
      theta: {compliant: {stiffness: 5729.5779513082325 N m/rad, gain: 0.02 deg/s/(N m)}}
    step: {y: 5 mm}
    stop:
      - "Fz > 10 N"
      - "abs(Fy) > 10 N"
      - "abs(Mtheta) > 1 N m"
      - "time_in_state > 1.5 s"
  Downward:
    description: 'Downward: 5 mm down, y and theta compliant, until the step or a threshold.'
    constraints:
      x: hold
      y: {compliant: {stiffness: 0.01 N/m, gain: 0.5 mm/s/N}}
      z: {force: 12 N, gain: 1 mm/s/N}
      phi: hold
      psi: hold
      theta: {compliant: {stiffness: 5729.5779513082325 N m/rad, gain: 0.02 deg/s/(N m)}}
    step: {z: -5 mm}
    stop:
      - "Fz > 10 N"
      - "abs(Fy) > 10 N"
      - "abs(Mtheta) > 1 N m"
      - "time_in_state > 3 s"
  CW:
    description: 'CW: turn theta by -1 deg about the peg''s bottom centre.'
    constraints:
      x: hold
      y: {compliant: {stiffness: 0.01 N/m, gain: 0.5 mm/s/N}}
      z: {force: 2 N, gain: 1 mm/s/N}
      phi: hold
      psi: hold
      theta: {velocity: -2 deg/s}
    step: {theta: -1 deg}
    stop:
      - "Fz > 10 N"
      - "abs(Fy) > 10 N"
      - "abs(Mtheta) > 1 N m"
      - "time_in_state > 1.5 s"
  CCW:
    description: 'CCW: turn theta by 1 deg about the peg''s bottom centre.'
    constraints:
      x: hold
      y: {compliant: {stiffness: 0.01 N/m, gain: 0.5 mm/s/N}}
      z: {force: 2 N, gain: 1 mm/s/N}
      phi: hold
      psi: hold
      theta: {velocity: 2 deg/s}
    step: {theta: 1 deg}
    stop:
      - "Fz > 10 N"
      - "abs(Fy) > 10 N"
      - "abs(Mtheta) > 1 N m"
      - "time_in_state > 1.5 s"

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
    description: Hold S0 a moment, then enter the tree.
    constraints:
      x: hold
      y: hold
      z: hold
      phi: hold
      psi: hold
      theta: hold
    until:
      - "time_in_state > 0.2 s -> tree"
    timeout: 1 s -> failed

tree:
  observations: models/peg_observation.json
  initial_belief:
    S0: 1.0
  root:
    element: Downward
    branches:
      c1:
        element: Downward
        branches:
          c2:
            result: success
          c3:
            result: success
      c10:
        element: Downward
        branches:
          c7:
            result: success
          c8:
            result: success
      c11:
        element: Downward
        branches:
          c10:
            result: success
          c2:
            result: success
          c3:
            result: success
          c5:
            result: failure
          c7:
            result: success
          c8:
            result: success
          c9:
            result: failure
      c12:
        element: Downward
        branches:
          c10:
            result: success
          c2:
            result: success
          c3:
            result: success
          c4:
            element: Right
            branches:
              c4:
                element: Downward
                branches:
                  c10:
                    element: Downward
                    branches:
                      c8:
                        result: success
                  c7:
                    element: CCW
                    branches:
                      c1:
                        element: Downward
                        branches:
                          c8:
                            result: success
                      c2:
                        result: success
                      c3:
                        result: success
                      c4:
                        result: success
                      c5:
                        result: success
                      c6:
                        result: success
                      c7:
                        result: success
                  c8:
                    result: success
              c5:
                element: Left
                branches:
                  c10:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                  c11:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c8:
                            result: success
                  c5:
                    element: Downward
                    branches:
                      c2:
                        result: success
                  c7:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                  c8:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c8:
                            result: success
                  c9:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
          c7:
            result: success
          c8:
            result: success
          c9:
            result: failure
      c2:
        element: Left
        branches:
          c10:
            element: Right
            branches:
              c2:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
              c3:
                element: CCW
                branches:
                  c1:
                    element: Downward
                    branches:
                      c8:
                        result: success
          c11:
            element: Right
            branches:
              c2:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
          c5:
            element: Downward
            branches:
              c2:
                result: success
              c3:
                result: success
          c7:
            element: Right
            branches:
              c2:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
              c3:
                element: CCW
                branches:
                  c1:
                    element: Downward
                    branches:
                      c8:
                        result: success
          c8:
            element: Right
            branches:
              c2:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
          c9:
            element: Right
            branches:
              c2:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
              c3:
                element: CCW
                branches:
                  c1:
                    element: Downward
                    branches:
                      c8:
                        result: success
      c3:
        element: Left
        branches:
          c10:
            element: Right
            branches:
              c2:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
              c3:
                element: CCW
                branches:
                  c1:
                    element: Downward
                    branches:
                      c7:
                        result: success
                      c8:
                        result: success
              c4:
                element: Downward
                branches:
                  c7:
                    element: CCW
                    branches:
                      c1:
                        element: Downward
                        branches:
                          c8:
                            result: success
                      c2:
                        result: success
                      c3:
                        result: success
                      c4:
                        result: success
                      c5:
                        result: success
                      c6:
                        result: success
                      c7:
                        result: success
                  c8:
                    result: success
              c5:
                element: Downward
                branches:
                  c4:
                    element: Left
                    branches:
                      c10:
                        element: Right
                        branches:
                          c2:
                            element: Downward
                            branches:
                              c8:
                                result: success
                      c7:
                        element: Right
                        branches:
                          c2:
                            element: Downward
                            branches:
                              c8:
                                result: success
                      c9:
                        element: Right
                        branches:
                          c2:
                            element: Downward
                            branches:
                              c8:
                                result: success
                  c7:
                    result: success
                  c8:
                    result: success
              c7:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
          c11:
            element: Right
            branches:
              c2:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
              c3:
                element: CCW
                branches:
                  c1:
                    element: Downward
                    branches:
                      c7:
                        result: success
                      c8:
                        result: success
          c2:
            element: Downward
            branches:
              c2:
                result: success
              c3:
                result: success
              c4:
                element: Right
                branches:
                  c4:
                    element: Downward
                    branches:
                      c10:
                        element: Downward
                        branches:
                          c8:
                            result: success
                      c7:
                        element: CCW
                        branches:
                          c1:
                            element: Downward
                            branches:
                              c8:
                                result: success
                          c2:
                            result: success
                          c3:
                            result: success
                          c4:
                            result: success
                          c5:
                            result: success
                          c6:
                            result: success
                          c7:
                            result: success
                      c8:
                        result: success
                  c5:
                    element: Left
                    branches:
                      c10:
                        element: Right
                        branches:
                          c2:
                            element: Downward
                            branches:
                              c8:
                                result: success
                      c11:
                        element: Right
                        branches:
                          c2:
                            element: Downward
                            branches:
                              c8:
                                result: success
                      c5:
                        element: Downward
                        branches:
                          c2:
                            result: success
                      c7:
                        element: Right
                        branches:
                          c2:
                            element: Downward
                            branches:
                              c8:
                                result: success
                      c8:
                        element: Right
                        branches:
                          c2:
                            element: Downward
                            branches:
                              c8:
                                result: success
                      c9:
                        element: Right
                        branches:
                          c2:
                            element: Downward
                            branches:
                              c7:
                                result: success
                              c8:
                                result: success
          c3:
            element: Right
            branches:
              c10:
                element: Left
                branches:
                  c10:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c3:
                        element: CCW
                        branches:
                          c1:
                            element: Downward
                            branches:
                              c8:
                                result: success
                      c4:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c5:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c7:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                  c11:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c3:
                        element: CCW
                        branches:
                          c1:
                            element: Downward
                            branches:
                              c7:
                                result: success
                              c8:
                                result: success
                  c13:
                    element: CW
                    branches:
                      c8:
                        element: Downward
                        branches:
                          c5:
                            result: failure
                          c7:
                            result: success
                          c8:
                            result: success
                  c5:
                    element: Downward
                    branches:
                      c2:
                        result: success
                      c3:
                        result: success
                  c7:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c3:
                        element: CCW
                        branches:
                          c1:
                            element: Downward
                            branches:
                              c8:
                                result: success
                  c8:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                  c9:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c3:
                        element: CCW
                        branches:
                          c1:
                            element: Downward
                            branches:
                              c8:
                                result: success
              c5:
                element: Left
                branches:
                  c10:
                    element: Right
                    branches:
                      c4:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c5:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c7:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                  c11:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c3:
                        element: CCW
                        branches:
                          c1:
                            element: Downward
                            branches:
                              c7:
                                result: success
                              c8:
                                result: success
              c7:
                element: Left
                branches:
                  c10:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c3:
                        element: CCW
                        branches:
                          c1:
                            element: Downward
                            branches:
                              c7:
                                result: success
                              c8:
                                result: success
                      c4:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c5:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c7:
                        element: Downward
                        branches:
                          c8:
                            result: success
                  c11:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c3:
                        element: CCW
                        branches:
                          c1:
                            element: Downward
                            branches:
                              c7:
                                result: success
                              c8:
                                result: success
                  c5:
                    element: Downward
                    branches:
                      c2:
                        result: success
                      c3:
                        result: success
                  c7:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c3:
                        element: CCW
                        branches:
                          c1:
                            element: Downward
                            branches:
                              c7:
                                result: success
                              c8:
                                result: success
                  c8:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c3:
                        element: CCW
                        branches:
                          c1:
                            element: Downward
                            branches:
                              c8:
                                result: success
                  c9:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c3:
                        element: CCW
                        branches:
                          c1:
                            element: Downward
                            branches:
                              c7:
                                result: success
                              c8:
                                result: success
          c4:
            element: Right
            branches:
              c4:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
              c5:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
              c7:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
          c5:
            element: CW
            branches:
              c5:
                element: Right
                branches:
                  c4:
                    element: Downward
                    branches:
                      c8:
                        result: success
                  c5:
                    element: Downward
                    branches:
                      c7:
                        result: success
                      c8:
                        result: success
              c6:
                element: Downward
                branches:
                  c5:
                    result: failure
                  c7:
                    result: success
                  c8:
                    result: success
              c7:
                element: Right
                branches:
                  c4:
                    element: Downward
                    branches:
                      c7:
                        result: success
                      c8:
                        result: success
                  c5:
                    element: Downward
                    branches:
                      c7:
                        result: success
                      c8:
                        result: success
                  c7:
                    element: Downward
                    branches:
                      c7:
                        result: success
                      c8:
                        result: success
          c6:
            element: Right
            branches:
              c4:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
              c5:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
              c7:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
          c7:
            element: Right
            branches:
              c10:
                result: failure
              c2:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
              c3:
                element: CCW
                branches:
                  c1:
                    element: Downward
                    branches:
                      c7:
                        result: success
                      c8:
                        result: success
              c4:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
              c5:
                element: Downward
                branches:
                  c4:
                    element: Left
                    branches:
                      c10:
                        element: Right
                        branches:
                          c5:
                            element: Downward
                            branches:
                              c8:
                                result: success
                      c11:
                        element: Right
                        branches:
                          c2:
                            element: Downward
                            branches:
                              c8:
                                result: success
                  c7:
                    result: success
                  c8:
                    result: success
              c7:
                element: Downward
                branches:
                  c4:
                    element: Left
                    branches:
                      c10:
                        element: Right
                        branches:
                          c5:
                            element: Downward
                            branches:
                              c8:
                                result: success
                      c11:
                        element: Right
                        branches:
                          c2:
                            element: Downward
                            branches:
                              c8:
                                result: success
                  c7:
                    result: success
                  c8:
                    result: success
              c8:
                result: failure
          c8:
            element: Right
            branches:
              c10:
                result: failure
              c2:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
              c3:
                element: CCW
                branches:
                  c1:
                    element: Downward
                    branches:
                      c8:
                        result: success
              c4:
                element: Downward
                branches:
                  c10:
                    element: Downward
                    branches:
                      c1:
                        result: success
                      c10:
                        result: success
                      c11:
                        result: success
                      c12:
                        result: success
                      c2:
                        result: success
                      c3:
                        result: success
                      c4:
                        result: success
                      c5:
                        result: success
                      c6:
                        result: success
                      c7:
                        result: success
                      c8:
                        result: success
                      c9:
                        result: success
                  c11:
                    result: success
                  c7:
                    element: CCW
                    branches:
                      c1:
                        element: Downward
                        branches:
                          c1:
                            result: success
                          c10:
                            result: success
                          c11:
                            result: success
                          c12:
                            result: success
                          c2:
                            result: success
                          c3:
                            result: success
                          c4:
                            result: success
                          c5:
                            result: success
                          c6:
                            result: success
                          c7:
                            result: success
                          c8:
                            result: success
                          c9:
                            result: success
                      c2:
                        result: success
                      c3:
                        result: success
                      c4:
                        result: success
                      c5:
                        result: success
                      c6:
                        result: success
                      c7:
                        result: success
                  c8:
                    result: success
              c5:
                element: Downward
                branches:
                  c4:
                    element: Left
                    branches:
                      c10:
                        element: Right
                        branches:
                          c2:
                            element: Downward
                            branches:
                              c7:
                                result: success
                              c8:
                                result: success
                          c3:
                            element: CCW
                            branches:
                              c1:
                                element: Downward
                                branches:
                                  c8:
                                    result: success
                      c11:
                        element: Right
                        branches:
                          c2:
                            element: Downward
                            branches:
                              c7:
                                result: success
                              c8:
                                result: success
                      c5:
                        element: Downward
                        branches:
                          c2:
                            result: success
                          c3:
                            result: success
                      c7:
                        element: Right
                        branches:
                          c2:
                            element: Downward
                            branches:
                              c7:
                                result: success
                              c8:
                                result: success
                          c3:
                            element: CCW
                            branches:
                              c1:
                                element: Downward
                                branches:
                                  c8:
                                    result: success
                      c8:
                        element: Right
                        branches:
                          c2:
                            element: Downward
                            branches:
                              c7:
                                result: success
                              c8:
                                result: success
                      c9:
                        element: Right
                        branches:
                          c2:
                            element: Downward
                            branches:
                              c7:
                                result: success
                              c8:
                                result: success
                          c3:
                            element: CCW
                            branches:
                              c1:
                                element: Downward
                                branches:
                                  c8:
                                    result: success
                  c7:
                    result: success
                  c8:
                    result: success
              c7:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
              c8:
                result: failure
          c9:
            element: Right
            branches:
              c2:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
              c3:
                element: CCW
                branches:
                  c1:
                    element: Downward
                    branches:
                      c7:
                        result: success
                      c8:
                        result: success
              c4:
                element: Downward
                branches:
                  c10:
                    element: Downward
                    branches:
                      c1:
                        result: success
                      c10:
                        result: success
                      c11:
                        result: success
                      c12:
                        result: success
                      c2:
                        result: success
                      c3:
                        result: success
                      c4:
                        result: success
                      c5:
                        result: success
                      c6:
                        result: success
                      c7:
                        result: success
                      c8:
                        result: success
                      c9:
                        result: success
                  c11:
                    result: success
                  c7:
                    element: CCW
                    branches:
                      c1:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c2:
                        result: success
                      c3:
                        result: success
                      c4:
                        result: success
                      c5:
                        result: success
                      c6:
                        result: success
                      c7:
                        result: success
                  c8:
                    result: success
              c5:
                element: Left
                branches:
                  c10:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c3:
                        element: CCW
                        branches:
                          c1:
                            element: Downward
                            branches:
                              c8:
                                result: success
                  c11:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c3:
                        element: Downward
                        branches:
                          c7:
                            element: CCW
                            branches:
                              c1:
                                element: Downward
                                branches:
                                  c8:
                                    result: success
                              c2:
                                result: success
                              c3:
                                result: success
                              c4:
                                result: success
                              c5:
                                result: success
                              c6:
                                result: success
                              c7:
                                result: success
                          c8:
                            result: success
                  c13:
                    element: CW
                    branches:
                      c8:
                        element: Downward
                        branches:
                          c8:
                            result: success
                  c5:
                    element: Downward
                    branches:
                      c2:
                        result: success
                      c3:
                        result: success
                  c7:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c3:
                        element: CCW
                        branches:
                          c1:
                            element: Downward
                            branches:
                              c8:
                                result: success
                  c8:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                  c9:
                    element: Right
                    branches:
                      c2:
                        element: Downward
                        branches:
                          c7:
                            result: success
                          c8:
                            result: success
                      c3:
                        element: CCW
                        branches:
                          c1:
                            element: Downward
                            branches:
                              c8:
                                result: success
              c7:
                element: Downward
                branches:
                  c7:
                    result: success
                  c8:
                    result: success
      c5:
        element: Downward
        branches:
          c7:
            result: success
          c8:
            result: success
      c6:
        element: Downward
        branches:
          c5:
            result: failure
          c7:
            result: success
          c8:
            result: success
      c7:
        element: Downward
        branches:
          c2:
            result: success
          c3:
            result: success
          c5:
            result: failure
          c7:
            result: success
          c8:
            result: success
      c8:
        element: Downward
        branches:
          c7:
            result: success
          c8:
            result: success
      c9:
        element: Downward
        branches:
          c7:
            result: success
          c8:
            result: success
