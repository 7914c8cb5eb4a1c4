# Hostile input (issue 8): a folded constant that overflowed to inf in the generated code
name: arm
gravity: [0, 0, -9.81]
parameters: {l1: 0.5}
links:
  - joint: revolute
    a: "1e308*l1"
    alpha: 0
    d: l1
    theta: 0
    mass: 1
    com: [0, 0, 0]
    inertia: [0, 0, 0]
