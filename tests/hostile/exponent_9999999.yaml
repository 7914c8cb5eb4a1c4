# Hostile input (issue 8): an exact 10^-9999999
name: arm
gravity: [0, 0, -9.81]
parameters: {l1: 0.5}
links:
  - joint: revolute
    a: 1e-9999999
    alpha: 0
    d: l1
    theta: 0
    mass: 1
    com: [0, 0, 0]
    inertia: [0, 0, 0]
