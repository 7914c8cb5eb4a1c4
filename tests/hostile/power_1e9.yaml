# Hostile input (issue 8): an exact power of 10^9 digits (810 MB after 60 s before the bound)
name: arm
gravity: [0, 0, -9.81]
parameters: {l1: 0.5}
links:
  - joint: revolute
    a: "(1+1e-9)^1000000000"
    alpha: 0
    d: l1
    theta: 0
    mass: 1
    com: [0, 0, 0]
    inertia: [0, 0, 0]
