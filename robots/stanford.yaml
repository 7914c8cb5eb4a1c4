# Stanford (Scheinman) arm, six joints with a prismatic third joint, standard DH, as
# tabulated in Peter Corke's Robotics Toolbox for MATLAB, models/mdl_stanford.m. Corke cites
# for the kinematics "Modelling, trajectory calculation and servoing of a computer
# controlled arm", Stanford AIM-177, figure 2.3, and for the dynamics R. P. Paul, "Robot
# Manipulators: Mathematics, Programming and Control", MIT Press 1981, tables 6.5 and 6.6.
#
# Every number below is copied from mdl_stanford.m:
#   - DH: a = 0; d = [0.412, 0.154, q3, 0, 0, 0.263] m; alpha = [-pi/2, pi/2, 0, -pi/2,
#     pi/2, 0]; theta offsets 0 except the prismatic row's constant theta3 = -pi/2.
#   - masses m = [9.29, 5.01, 4.25, 1.08, 0.630, 0.51] kg.
#   - inertias `I` about the COM (diagonal) and centres of mass `r` in the link frames.
#   - joint limits: +-170 deg (joint 5: +-90 deg) from Dobrotin & Scheinman, IJCAI 1973;
#     joint 3 from 12 to 12 + 38 inches (Corke's estimate from the 38 in rack).
#   - gravity (0, 0, -9.81): the toolbox default.
# Motor (armature) inertia `Jm` is not part of a dhgen model.
#
# Caveats, kept visible rather than silently "fixed":
#   - Link 5's inertia (0.003, 0.0004, 0) breaks the triangle inequality (Iyy + Izz =
#     0.0004 < Ixx = 0.003), so no rigid body has it. It is the published table's value
#     (rounded to one significant digit); allow_nonphysical_inertia tells the loader to
#     accept it, and the loader warns about link 5.
#   - Some of Corke's COM values are implausible for an arm of this size: link 2 at
#     y = -1.054 m, link 3 at z = -6.447 m, link 6 at z = 1.554 m. They look like Paul's
#     table transcribed with an inconsistent unit scale, but Paul's original could not be
#     checked here, so Corke's numbers are kept exactly as he tabulates them; this model is
#     a cross-check against the toolbox, not a physical description of the arm.
name: stanford
description: Stanford arm (prismatic joint 3), Corke's mdl_stanford (Paul 1981 dynamics)
convention: standard
gravity: [0, 0, -9.81]
task: [x, y, z]
allow_nonphysical_inertia: true   # link 5, see above
links:
  - joint: revolute
    a: 0
    alpha: -pi/2
    d: 0.412
    theta: 0
    mass: 9.29
    com: [0, 0.0175, -0.1105]
    inertia: [0.276, 0.255, 0.071]
    limits: [-170*pi/180, 170*pi/180]
  - joint: revolute
    a: 0
    alpha: pi/2
    d: 0.154
    theta: 0
    mass: 5.01
    com: [0, -1.054, 0]
    inertia: [0.108, 0.018, 0.100]
    limits: [-170*pi/180, 170*pi/180]
  - joint: prismatic
    a: 0
    alpha: 0
    d: 0
    theta: -pi/2
    mass: 4.25
    com: [0, 0, -6.447]
    inertia: [2.51, 2.51, 0.006]
    limits: [12*0.0254, (12+38)*0.0254]
  - joint: revolute
    a: 0
    alpha: -pi/2
    d: 0
    theta: 0
    mass: 1.08
    com: [0, 0.092, -0.054]
    inertia: [0.002, 0.001, 0.001]
    limits: [-170*pi/180, 170*pi/180]
  - joint: revolute
    a: 0
    alpha: pi/2
    d: 0
    theta: 0
    mass: 0.630
    com: [0, 0.566, 0.003]
    inertia: [0.003, 0.0004, 0]
    limits: [-90*pi/180, 90*pi/180]
  - joint: revolute
    a: 0
    alpha: 0
    d: 0.263
    theta: 0
    mass: 0.51
    com: [0, 0, 1.554]
    inertia: [0.013, 0.013, 0.0003]
    limits: [-170*pi/180, 170*pi/180]
