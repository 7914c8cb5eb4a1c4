# Hostile input (issue 8): robot named Eigen (the generated namespace hid Eigen::)
name: Eigen
gravity: [0, 0, -9.81]
parameters: {l1: 0.5}
links:
  - joint: revolute
    a: 0.5
    alpha: 0
    d: l1
    theta: 0
    mass: 1
    com: [0, 0, 0]
    inertia: [0, 0, 0]
