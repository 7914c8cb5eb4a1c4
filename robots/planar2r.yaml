# Planar 2R arm of the thesis (Flores Díaz, UNAM 2013), as docs/methods.md §2 restates it.
#
# Sources of the numbers:
#   - DH rows, a1 = a2 = 0.25 m, alpha = d = theta offset = 0: thesis table 2.2.
#   - gravity (0, -9.81, 0): the arm moves in a vertical plane with y up (docs/methods.md §2).
#   - m1 = m2 = 1 kg: the masses chapters 5 and 6 of the thesis use.
#   - uniform thin rods (thesis, docs/methods.md §2): the COM is at mid-link, which in the link's
#     own DH frame (at the distal end of the link, x along the link) is (-l/2, 0, 0); the
#     inertia about the COM is m l^2/12 about both axes perpendicular to the rod, 0 along it.
# Link lengths and masses are named parameters so that design studies can vary them.
name: planar2r
description: Planar 2R arm in a vertical plane, thesis table 2.2 (uniform thin rods)
convention: standard
gravity: [0, -9.81, 0]
task: [x, y]
parameters:
  l1: 0.25   # m, thesis table 2.2
  l2: 0.25   # m, thesis table 2.2
  m1: 1.0    # kg, thesis chapters 5 and 6
  m2: 1.0    # kg, thesis chapters 5 and 6
links:
  - name: shoulder
    joint: revolute
    a: l1
    alpha: 0
    d: 0
    theta: 0
    mass: m1
    com: [-l1/2, 0, 0]
    inertia: [0, m1*l1^2/12, m1*l1^2/12]
  - name: elbow
    joint: revolute
    a: l2
    alpha: 0
    d: 0
    theta: 0
    mass: m2
    com: [-l2/2, 0, 0]
    inertia: [0, m2*l2^2/12, m2*l2^2/12]
