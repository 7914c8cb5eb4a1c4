# Hostile input (issue 8): 0 exactly, 0.745 in double precision
name: arm
gravity: [0, 0, -9.81]
parameters: {l1: 0.5}
links:
  - joint: revolute
    a: "1e8*sqrt(0.1+0.2-0.3)"
    alpha: 0
    d: l1
    theta: 0
    mass: 1
    com: [0, 0, 0]
    inertia: [0, 0, 0]
