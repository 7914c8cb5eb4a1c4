# Hostile input (issue 8): real in double precision, imaginary exactly (fk silently differed)
name: arm
gravity: [0, 0, -9.81]
parameters: {l1: 0.5}
links:
  - joint: revolute
    a: "1+1e8*sqrt(0.1+0.2-0.3-5e-17)"
    alpha: 0
    d: l1
    theta: 0
    mass: 1
    com: [0, 0, 0]
    inertia: [0, 0, 0]
