# Hostile input (issue 24): 8008 terms once expanded, which the derivation multiplies further
name: arm
gravity: [0, -9.81, 0]
parameters: {l1: 0.25, l2: 0.25, l3: 0.1, l4: 0.1, l5: 0.1, l6: 0.1}
links:
  - joint: revolute
    a: "(l1+l2+l3+l4+l5+l6+1)^10"
    alpha: 0
    d: 0
    theta: 0
    mass: 1
    com: [-l1/2, 0, 0]
    inertia: [0, l1^2/12, l1^2/12]
  - joint: revolute
    a: l2
    alpha: 0
    d: 0
    theta: 0
    mass: 1
    com: [-l2/2, 0, 0]
    inertia: [0, l2^2/12, l2^2/12]
