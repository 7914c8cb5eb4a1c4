# The PUMA 560's kinematics in modified DH (Craig, "Introduction to Robotics", the PUMA 560
# frame assignment of its chapter 3: alpha_{i-1}, a_{i-1}, d_i = (0, 0, 0), (-90 deg, 0, 0),
# (0, a2, d3), (-90 deg, a3, d4), (90 deg, 0, 0), (-90 deg, 0, 0)) with the lengths of
# robots/puma560.yaml (a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318 m), and a 0.1 m tool
# offset along the last axis, so that the end frame is not the wrist centre. Uniform placeholder
# masses: a test model for the closed-form inverse kinematics of a modified-DH spherical-wrist
# arm (tests/test_ik_closed.cpp), not a dynamic model of the arm.
name: puma560_craig
description: PUMA 560 kinematics in Craig's modified DH, placeholder inertia (IK tests)
convention: modified
gravity: [0, 0, -9.81]
task: [x, y, z]
links:
  - joint: revolute
    a: 0
    alpha: 0
    d: 0
    theta: 0
    mass: 1
    com: [0, 0, 0]
    inertia: [0.01, 0.01, 0.01]
    limits: [-pi, pi]
  - joint: revolute
    a: 0
    alpha: -pi/2
    d: 0
    theta: 0
    mass: 1
    com: [0, 0, 0]
    inertia: [0.01, 0.01, 0.01]
    limits: [-pi, pi]
  - joint: revolute
    a: 0.4318
    alpha: 0
    d: 0.15005
    theta: 0
    mass: 1
    com: [0, 0, 0]
    inertia: [0.01, 0.01, 0.01]
    limits: [-pi, pi]
  - joint: revolute
    a: 0.0203
    alpha: -pi/2
    d: 0.4318
    theta: 0
    mass: 1
    com: [0, 0, 0]
    inertia: [0.01, 0.01, 0.01]
    limits: [-pi, pi]
  - joint: revolute
    a: 0
    alpha: pi/2
    d: 0
    theta: 0
    mass: 1
    com: [0, 0, 0]
    inertia: [0.01, 0.01, 0.01]
    limits: [-pi, pi]
  - joint: revolute
    a: 0
    alpha: -pi/2
    d: 0
    theta: 0
    mass: 1
    com: [0, 0, 0]
    inertia: [0.01, 0.01, 0.01]
    limits: [-pi, pi]
  - joint: fixed
    a: 0
    alpha: 0
    d: 0.1
    theta: 0
    mass: 0
    com: [0, 0, 0]
    inertia: [0, 0, 0]
