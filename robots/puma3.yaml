# PUMA, first three joints, as the thesis (Flores Díaz, UNAM 2013) models it and docs/methods.md
# §2 restates it: left-arm configuration, standard DH, the wrist centre as a fixed fourth row.
#
# Sources of the numbers:
#   - DH rows (a, alpha, d, theta): thesis table 2.3, with h = 0.6604, g = 0.14909,
#     k = 0.432, l = 0.02032, f = 0.432 m:
#       1: (0, +pi/2, h, q1 + pi)   2: (k, 0, g, q2 + pi)   3: (l, -pi/2, 0, q3 - pi/2)
#       4: (0, +pi/2, f, 0), fixed (wrist centre offset).
#     Check: at q = 0 the end point is (0.864, 0.14909, 0.68072) (docs/methods.md §2), verified
#     by multiplying the four DH matrices.
#   - gravity (0, 0, -9.81): docs/methods.md §2.
#   - masses 2.27, 15.91, 11.36 kg and the principal inertias about the COM in link axes
#     (Ix, Iy, Iz): thesis table 3.1.
#   - centres of mass: ASSUMED. The thesis shows the COMs only in a figure and gives no
#     numbers, so this file states its own choice (docs/methods.md §2 asks for exactly this):
#       link 1: on its joint axis, at the frame-1 origin, (0, 0, 0);
#       link 2: at mid-link along its x axis, (-k/2, 0, 0) = (-0.216, 0, 0);
#       link 3: half-way from the frame-3 origin to the wrist centre along z3, (0, 0, f/2).
#     These are consistent with the inertias: each link's smallest principal moment lies
#     along its long axis (y1 = the joint-1 axis, x2, z3).
#   - the fixed row 4 carries no body: mass 0.
#
# Link 1's published inertia (0.00376, 0.0169, 0.00376) breaks the triangle inequality
# (Ix + Iz = 0.00752 < Iy = 0.0169), so no rigid body has it. Link 1 only ever rotates about
# the joint-1 axis, which is its own y axis (alpha1 = pi/2), and its COM is on that axis, so
# only Iy = 0.0169 enters the dynamics; the thesis value is kept, and the loader is told to
# accept it (it reports a warning naming the link).
name: puma3
description: PUMA first three joints plus wrist-centre offset, thesis tables 2.3 and 3.1
convention: standard
gravity: [0, 0, -9.81]
task: [x, y, z]
allow_nonphysical_inertia: true   # link 1, see above
links:
  - name: waist
    joint: revolute
    a: 0
    alpha: pi/2
    d: 0.6604          # h
    theta: pi          # q1 + pi
    mass: 2.27
    com: [0, 0, 0]     # assumed, on the joint-1 axis
    inertia: [0.00376, 0.0169, 0.00376]
  - name: shoulder
    joint: revolute
    a: 0.432           # k
    alpha: 0
    d: 0.14909         # g
    theta: pi          # q2 + pi
    mass: 15.91
    com: [-0.216, 0, 0]   # assumed, mid-link along x2
    inertia: [0.1237, 0.9897, 0.9897]
  - name: elbow
    joint: revolute
    a: 0.02032         # l
    alpha: -pi/2
    d: 0
    theta: -pi/2       # q3 - pi/2
    mass: 11.36
    com: [0, 0, 0.216]    # assumed, half-way to the wrist centre along z3
    inertia: [0.7067, 0.7067, 0.0074]
  - name: wrist_centre
    joint: fixed
    a: 0
    alpha: pi/2
    d: 0.432           # f
    theta: 0
    mass: 0
    com: [0, 0, 0]
    inertia: [0, 0, 0]
