# Franka Emika Panda, seven joints and the flange, MODIFIED (Craig) DH.
#
# Sources of the numbers:
#   - Kinematics: Franka's published modified-DH table (Franka Control Interface
#     documentation, "Robot and interface specifications"), as also used by Gaz et al.
#     (matlab/utils/Load_Franka_DH.m in github.com/marcocognetti/FrankaEmikaPandaDynModel).
#     Row i holds (a_{i-1}, alpha_{i-1}, d_i, theta_i):
#       a = [0, 0, 0, 0.0825, -0.0825, 0, 0.088] m, d = [0.333, 0, 0.316, 0, 0.384, 0, 0] m,
#       alpha = [0, -pi/2, pi/2, pi/2, -pi/2, pi/2, pi/2], theta offsets 0,
#     and a fixed flange row (a = 0, alpha = 0, d = 0.107 m).
#     Check: at q = 0 the flange is at (0.088, 0, 0.926), verified by multiplying the
#     eight modified-DH matrices.
#   - Joint limits: the same Franka specification (rad).
#   - Inertial parameters (masses, COMs and inertias about the COM, in the link frames of
#     this DH table): C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano, A. De Luca,
#     "Dynamic Identification of the Franka Emika Panda Robot With Retrieval of Feasible
#     Parameters Using Penalty-Based Optimization", IEEE Robotics and Automation Letters
#     4(4), 2019, supplementary material tables VIII and IX, as transcribed by the authors
#     in matlab/ConvertDynPars2VREP/DynPars2VREP.m of the repository above. There each
#     inertia row is [Ixx, Ixy, Ixz, Iyy, Iyz, Izz]; here it is reordered to dhgen's
#     [Ixx, Iyy, Izz, Ixy, Iyz, Ixz].
#     Link 1's COM along its axis (z) is not identifiable from joint torques and is 0 there.
#   - gravity (0, 0, -9.81) in the base frame; the flange carries no body (mass 0).
# Friction, also identified by Gaz et al., is not part of a dhgen model.
name: panda
description: Franka Emika Panda, modified DH, inertial parameters of Gaz et al. (RA-L 2019)
convention: modified
gravity: [0, 0, -9.81]
task: [x, y, z]
links:
  - joint: revolute
    a: 0
    alpha: 0
    d: 0.333
    theta: 0
    mass: 4.970684
    com: [3.875e-03, 2.081e-03, 0]
    inertia: [7.0337e-01, 7.0661e-01, 9.1170e-03, -1.3900e-04, 1.9169e-02, 6.7720e-03]
    limits: [-2.8973, 2.8973]
  - joint: revolute
    a: 0
    alpha: -pi/2
    d: 0
    theta: 0
    mass: 0.646926
    com: [-3.141e-03, -2.872e-02, 3.495e-03]
    inertia: [7.9620e-03, 2.8110e-02, 2.5995e-02, -3.9250e-03, 7.0400e-04, 1.0254e-02]
    limits: [-1.7628, 1.7628]
  - joint: revolute
    a: 0
    alpha: pi/2
    d: 0.316
    theta: 0
    mass: 3.228604
    com: [2.7518e-02, 3.9252e-02, -6.6502e-02]
    inertia: [3.7242e-02, 3.6155e-02, 1.0830e-02, -4.7610e-03, -1.2805e-02, -1.1396e-02]
    limits: [-2.8973, 2.8973]
  - joint: revolute
    a: 0.0825
    alpha: pi/2
    d: 0
    theta: 0
    mass: 3.587895
    com: [-5.317e-02, 1.04419e-01, 2.7454e-02]
    inertia: [2.5853e-02, 1.9552e-02, 2.8323e-02, 7.7960e-03, 8.6410e-03, -1.3320e-03]
    limits: [-3.0718, -0.0698]
  - joint: revolute
    a: -0.0825
    alpha: -pi/2
    d: 0.384
    theta: 0
    mass: 1.225946
    com: [-1.1953e-02, 4.1065e-02, -3.8437e-02]
    inertia: [3.5549e-02, 2.9474e-02, 8.6270e-03, -2.1170e-03, 2.2900e-04, -4.0370e-03]
    limits: [-2.8973, 2.8973]
  - joint: revolute
    a: 0
    alpha: pi/2
    d: 0
    theta: 0
    mass: 1.666555
    com: [6.0149e-02, -1.4117e-02, -1.0517e-02]
    inertia: [1.9640e-03, 4.3540e-03, 5.4330e-03, 1.0900e-04, 3.4100e-04, -1.1580e-03]
    limits: [-0.0175, 3.7525]
  - joint: revolute
    a: 0.088
    alpha: pi/2
    d: 0
    theta: 0
    mass: 0.735522
    com: [1.0517e-02, -4.252e-03, 6.1597e-02]
    inertia: [1.2516e-02, 1.0027e-02, 4.8150e-03, -4.2800e-04, -7.4100e-04, -1.1960e-03]
    limits: [-2.8973, 2.8973]
  - name: flange
    joint: fixed
    a: 0
    alpha: 0
    d: 0.107
    theta: 0
    mass: 0
    com: [0, 0, 0]
    inertia: [0, 0, 0]
