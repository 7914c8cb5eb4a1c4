# Hostile input (issue 24): every value within its 64 terms, their products in the chain's
# constants (the inertia m |c|^2 of the link: about 260000 terms) beyond the budget
name: arm
gravity: [0, 0, -9.81]
parameters: {w1: 0.01, w2: 0.01, w3: 0.01, w4: 0.01, w5: 0.01, w6: 0.01, w7: 0.01, w8: 0.01, x1: 0.01, x2: 0.01, x3: 0.01, x4: 0.01, x5: 0.01, x6: 0.01, x7: 0.01, x8: 0.01, y1: 0.01, y2: 0.01, y3: 0.01, y4: 0.01, y5: 0.01, y6: 0.01, y7: 0.01, y8: 0.01, z1: 0.01, z2: 0.01, z3: 0.01, z4: 0.01, z5: 0.01, z6: 0.01, z7: 0.01, z8: 0.01}
links:
  - joint: revolute
    a: 0.5
    alpha: 0
    d: 0
    theta: 0
    mass: "(w1+w2+w3+w4+w5+w6+w7+w8)*(x1+x2+x3+x4+x5+x6+x7+x8)"
    com: ["(y1+y2+y3+y4+y5+y6+y7+y8)*(z1+z2+z3+z4+z5+z6+z7+z8)", 0, 0]
    inertia: [0, 0, 0]
