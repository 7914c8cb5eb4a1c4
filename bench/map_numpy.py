#!/usr/bin/python3
"""The planar 2R map of `dhgen map` (IK on the elbow-down branch, J, M, g, velocity and
acceleration ellipses by batched eigh, kappa_r, w, DCI, det M, static torque) in numpy, as the
baseline of the map benchmark in docs/benchmarks.md. Closed forms of docs/methods.md §2-6.

    /usr/bin/python3 bench/map_numpy.py [radii] [angles]     (default 1000 x 1000)

Prints the seconds of the computation (not of the interpreter's start) and a checksum.
"""
import sys
import time

import numpy as np

a1 = a2 = 0.25
m1 = m2 = 1.0
g0 = 9.81
lc1, lc2 = a1 / 2, a2 / 2
I1, I2 = m1 * a1 ** 2 / 12, m2 * a2 ** 2 / 12


def ellipse(G):
    """Semi-axes (major first) and the major axis's line angle of the image of |x| = 1."""
    lam, vec = np.linalg.eigh(G @ np.swapaxes(G, -1, -2))  # ascending
    semi = np.sqrt(np.clip(lam[..., ::-1], 0, None))
    psi = np.mod(np.arctan2(vec[..., 1, 1], vec[..., 0, 1]), np.pi)
    return semi, psi


def run(nr, na):
    r = np.linspace(0.01, 0.49, nr)[:, None]
    phi = (2 * np.pi * np.arange(na) / na)[None, :]
    x, y = r * np.cos(phi), r * np.sin(phi)
    c2 = np.clip((x * x + y * y - a1 * a1 - a2 * a2) / (2 * a1 * a2), -1, 1)
    q2 = np.arccos(c2)
    q1 = np.arctan2(y, x) - np.arctan2(a2 * np.sin(q2), a1 + a2 * np.cos(q2))
    s1, c1, s12, c12 = np.sin(q1), np.cos(q1), np.sin(q1 + q2), np.cos(q1 + q2)
    cq2 = np.cos(q2)
    J = np.empty(r.shape[:1] + phi.shape[1:] + (2, 2))
    J[..., 0, 0] = -a1 * s1 - a2 * s12
    J[..., 0, 1] = -a2 * s12
    J[..., 1, 0] = a1 * c1 + a2 * c12
    J[..., 1, 1] = a2 * c12
    M = np.empty_like(J)
    M[..., 0, 0] = I1 + I2 + m1 * lc1 ** 2 + m2 * (a1 ** 2 + lc2 ** 2 + 2 * a1 * lc2 * cq2)
    M[..., 0, 1] = M[..., 1, 0] = I2 + m2 * (lc2 ** 2 + a1 * lc2 * cq2)
    M[..., 1, 1] = I2 + m2 * lc2 ** 2
    g = np.stack([(m1 * lc1 + m2 * a1) * g0 * c1 + m2 * lc2 * g0 * c12, m2 * lc2 * g0 * c12], axis=-1)
    G = J @ np.linalg.inv(M)
    vel, vel_psi = ellipse(J)
    acc, acc_psi = ellipse(G)
    kappa_r = vel[..., 1] / vel[..., 0]
    kappa_a = acc[..., 1] / acc[..., 0]
    w = np.abs(np.linalg.det(J))
    det_M = np.linalg.det(M)
    sigma = np.trace(M, axis1=-2, axis2=-1) / 2
    dci = 0.5 * ((M[..., 0, 0] - sigma) ** 2 + (M[..., 1, 1] - sigma) ** 2 + M[..., 0, 1] ** 2)
    center = -np.einsum("...ij,...j->...i", G, g)
    return sum(float(np.sum(v)) for v in (vel, vel_psi, acc, acc_psi, kappa_r, kappa_a, w, det_M, dci, center, g))


if __name__ == "__main__":
    nr = int(sys.argv[1]) if len(sys.argv) > 1 else 1000
    na = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
    start = time.perf_counter()
    checksum = run(nr, na)
    print(f"{nr} x {na} planar2r map in numpy: {time.perf_counter() - start:.3f} s (checksum {checksum:.6g})")
