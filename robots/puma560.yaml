# Unimation PUMA 560, six joints, standard DH, with the widely used parameter set of
# Armstrong, Khatib & Burdick, "The explicit dynamic model and inertial parameters of the
# PUMA 560 arm", IEEE ICRA 1986, as tabulated in Peter Corke's Robotics Toolbox for MATLAB,
# models/mdl_puma560.m ("params of 8/95"; Corke & Armstrong-Helouvry, ICRA 1994).
#
# Every number below is copied from mdl_puma560.m:
#   - DH: a = [0, 0.4318, 0.0203, 0, 0, 0] m, d = [0, 0, 0.15005, 0.4318, 0, 0] m,
#     alpha = [pi/2, 0, -pi/2, pi/2, -pi/2, 0], theta offsets 0.
#     Check: at q = 0 the wrist point is (0.4521, -0.15005, 0.4318), verified by
#     multiplying the six DH matrices.
#   - masses m = [0, 17.4, 4.8, 0.82, 0.34, 0.09] kg. Corke's note: m1 is 0 because
#     Armstrong found no value for it and it does not enter the dynamics.
#   - centres of mass `r` in the link frames, inertias `I` about the COM (diagonal).
#   - joint limits `qlim` (Corke cites Wang & Chen, IEEE Trans. RA 7(4), 1991), in degrees.
#   - gravity (0, 0, -9.81): the toolbox default.
#   - motors and gears (the same file; Corke & Armstrong-Helouvry 1994): motor inertia Jm
#     = [200e-6, 200e-6, 200e-6, 33e-6, 33e-6, 33e-6] kg m^2, gear ratio G = [-62.6111,
#     107.815, -53.7063, 76.0364, 71.923, 76.686], viscous friction B = [1.48e-3, 0.817e-3,
#     1.38e-3, 71.2e-6, 82.6e-6, 36.7e-6] N m s/rad and Coulomb friction Tc = [0.395 -0.435],
#     [0.126 -0.071], [0.132 -0.105], [11.2e-3 -16.9e-3], [9.26e-3 -14.5e-3], [3.96e-3 -10.5e-3]
#     N m (for positive and negative joint velocity), all measured at the motor. dhgen refers
#     them to the joint as the toolbox's Link.friction and rne do (docs/methods.md §4): M gains
#     G^2 Jm on its diagonal, tau gains G^2 B qd + |G| Tc(qd).
#
# Two published inertias break the triangle inequality I1 + I2 >= I3 that every rigid body
# satisfies; both are kept unchanged so that the model matches the toolbox and the
# literature that uses this parameter set, and allow_nonphysical_inertia tells the loader
# to accept them (it still reports a warning naming each link):
#   - link 1, (0, 0.35, 0): Ixx + Izz = 0 < Iyy. Armstrong et al. report only the inertia
#     about the joint-1 axis. That axis is link 1's own y axis (alpha1 = pi/2), link 1
#     rotates about nothing else and its mass is 0, so Iyy = 0.35 is the only component
#     that enters the dynamics.
#   - link 3, (0.066, 0.086, 0.0125): Ixx + Izz = 0.0785 < Iyy = 0.086, short by 9 %,
#     presumably an error of the published estimate. Unlike link 1 all three components
#     matter here; the value is kept as published rather than adjusted by hand, so results
#     stay comparable with the toolbox's.
name: puma560
description: Unimation PUMA 560, Armstrong-Khatib-Burdick 1986 parameters as in Corke's mdl_puma560
convention: standard
gravity: [0, 0, -9.81]
task: [x, y, z]
allow_nonphysical_inertia: true   # links 1 and 3, see above
links:
  - joint: revolute
    a: 0
    alpha: pi/2
    d: 0
    theta: 0
    mass: 0
    com: [0, 0, 0]
    inertia: [0, 0.35, 0]
    limits: [-160*pi/180, 160*pi/180]
    Jm: 200e-6
    G: -62.6111
    B: 1.48e-3
    Tc: [0.395, -0.435]
  - joint: revolute
    a: 0.4318
    alpha: 0
    d: 0
    theta: 0
    mass: 17.4
    com: [-0.3638, 0.006, 0.2275]
    inertia: [0.13, 0.524, 0.539]
    limits: [-45*pi/180, 225*pi/180]
    Jm: 200e-6
    G: 107.815
    B: 0.817e-3
    Tc: [0.126, -0.071]
  - joint: revolute
    a: 0.0203
    alpha: -pi/2
    d: 0.15005
    theta: 0
    mass: 4.8
    com: [-0.0203, -0.0141, 0.070]
    inertia: [0.066, 0.086, 0.0125]
    limits: [-225*pi/180, 45*pi/180]
    Jm: 200e-6
    G: -53.7063
    B: 1.38e-3
    Tc: [0.132, -0.105]
  - joint: revolute
    a: 0
    alpha: pi/2
    d: 0.4318
    theta: 0
    mass: 0.82
    com: [0, 0.019, 0]
    inertia: [1.8e-3, 1.3e-3, 1.8e-3]
    limits: [-110*pi/180, 170*pi/180]
    Jm: 33e-6
    G: 76.0364
    B: 71.2e-6
    Tc: [11.2e-3, -16.9e-3]
  - joint: revolute
    a: 0
    alpha: -pi/2
    d: 0
    theta: 0
    mass: 0.34
    com: [0, 0, 0]
    inertia: [0.3e-3, 0.4e-3, 0.3e-3]
    limits: [-100*pi/180, 100*pi/180]
    Jm: 33e-6
    G: 71.923
    B: 82.6e-6
    Tc: [9.26e-3, -14.5e-3]
  - joint: revolute
    a: 0
    alpha: 0
    d: 0
    theta: 0
    mass: 0.09
    com: [0, 0, 0.032]
    inertia: [0.15e-3, 0.15e-3, 0.04e-3]
    limits: [-266*pi/180, 266*pi/180]
    Jm: 33e-6
    G: 76.686
    B: 36.7e-6
    Tc: [3.96e-3, -10.5e-3]
