# Hostile input (issue 8, found by the fuzzer): an alias inside its own anchor makes a cycle
# that a recursive walk follows until the stack overflows
name: arm
gravity: [0, 0, -9.81]
loop: &a [x, *a]
links:
  - {joint: revolute, a: 0.5, alpha: 0, d: 0, theta: 0, mass: 1, com: [0, 0, 0], inertia: [0, 0, 0]}
