# Hostile input (issue 8): a degree-4096 expansion through nesting
name: arm
gravity: [0, 0, -9.81]
parameters: {l1: 0.5}
links:
  - joint: revolute
    a: "((l1+1)^64)^64"
    alpha: 0
    d: l1
    theta: 0
    mass: 1
    com: [0, 0, 0]
    inertia: [0, 0, 0]
