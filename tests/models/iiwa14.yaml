# KUKA LBR iiwa 14 R820, seven revolute joints, STANDARD DH: a test arm that is not bundled,
# redundant for a position task (7 joints, 3 rows).
#
# Kinematics: the published DH table of the iiwa 14 (KUKA's data sheet dimensions: base to
# shoulder 0.36 m, shoulder to elbow 0.42 m, elbow to wrist 0.40 m, wrist to flange 0.126 m):
#   a = 0, d = [0.36, 0, 0.42, 0, 0.4, 0, 0.126] m,
#   alpha = [-pi/2, pi/2, pi/2, -pi/2, -pi/2, pi/2, 0], theta offsets 0.
# Joint limits: KUKA's data sheet (+-170, +-120, +-170, +-120, +-170, +-120, +-175 degrees).
# Inertial parameters: ILLUSTRATIVE, not identified. The masses are those of the iiwa_stack
# URDF (4, 4, 3, 2.7, 1.7, 1.8, 0.3 kg); centres of mass and inertias are values of the same
# magnitude placed in the DH frames by hand, so that gravity and every coupling term are non-zero.
name: iiwa14
description: KUKA LBR iiwa 14, standard DH, illustrative inertial parameters (test model)
convention: standard
gravity: [0, 0, -9.81]
task: [x, y, z]
links:
  - joint: revolute
    a: 0
    alpha: -pi/2
    d: 0.36
    theta: 0
    mass: 4
    com: [0, 0.03, 0.12]
    inertia: [0.1, 0.09, 0.02]
    limits: [-170*pi/180, 170*pi/180]
  - joint: revolute
    a: 0
    alpha: pi/2
    d: 0
    theta: 0
    mass: 4
    com: [0.0003, 0.059, 0.042]
    inertia: [0.05, 0.018, 0.044]
    limits: [-120*pi/180, 120*pi/180]
  - joint: revolute
    a: 0
    alpha: pi/2
    d: 0.42
    theta: 0
    mass: 3
    com: [0, 0.03, -0.13]
    inertia: [0.08, 0.075, 0.01]
    limits: [-170*pi/180, 170*pi/180]
  - joint: revolute
    a: 0
    alpha: -pi/2
    d: 0
    theta: 0
    mass: 2.7
    com: [0, 0.067, 0.034]
    inertia: [0.03, 0.01, 0.029]
    limits: [-120*pi/180, 120*pi/180]
  - joint: revolute
    a: 0
    alpha: -pi/2
    d: 0.4
    theta: 0
    mass: 1.7
    com: [0.0001, 0.021, -0.076]
    inertia: [0.02, 0.018, 0.005]
    limits: [-170*pi/180, 170*pi/180]
  - joint: revolute
    a: 0
    alpha: pi/2
    d: 0
    theta: 0
    mass: 1.8
    com: [0, 0.0006, 0.0004]
    inertia: [0.005, 0.0036, 0.0047]
    limits: [-120*pi/180, 120*pi/180]
  - joint: revolute
    a: 0
    alpha: 0
    d: 0.126
    theta: 0
    mass: 0.3
    com: [0, 0, -0.02]
    inertia: [0.001, 0.001, 0.001]
    limits: [-175*pi/180, 175*pi/180]
