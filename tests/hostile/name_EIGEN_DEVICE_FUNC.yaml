# Hostile input (issue 8): parameter named EIGEN_DEVICE_FUNC, a macro of the kernels' headers
name: arm
gravity: [0, 0, -9.81]
parameters: {l1: 0.5, EIGEN_DEVICE_FUNC: 1}
links:
  - joint: revolute
    a: 0.5
    alpha: 0
    d: l1
    theta: 0
    mass: 1
    com: [0, 0, 0]
    inertia: [0, 0, 0]
