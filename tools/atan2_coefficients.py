#!/usr/bin/env python3
"""The coefficients of runtime/analysis/fast_atan2.hpp, recomputed (needs python3-mpmath).

atan u = u + u z P(z), z = u^2, |u| <= tan(pi/8): P of degree 10 by least squares at 40
Chebyshev nodes of [0, tan(pi/8)^2], weighted by z (so that the fit minimises the relative
error of atan u), in 60-digit arithmetic; printed rounded to double. Also the k pi/4 constants
in two parts (hi, lo) and the largest relative error of the formula itself.
"""
import mpmath as mp

mp.mp.dps = 60
zmax = mp.tan(mp.pi / 8) ** 2


def h(z):
    s = mp.sqrt(z)
    return (mp.atan(s) - s) / (s * z)


degree, nodes = 10, 40
zs = [zmax * (1 + mp.cos(mp.pi * (2 * k + 1) / (2 * nodes))) / 2 for k in range(nodes)]
A = mp.matrix(nodes, degree + 1)
b = mp.matrix(nodes, 1)
for i, z in enumerate(zs):
    for j in range(degree + 1):
        A[i, j] = z * z**j
    b[i] = z * h(z)
c = mp.qr_solve(A, b)[0]
print("P:", ", ".join(repr(float(x)) for x in c))
for k in range(5):
    v = k * mp.pi / 4
    print(f"{k} pi/4: hi {float(v)!r} lo {float(v - mp.mpf(float(v)))!r}")
worst = max(abs(z * (sum(c[j] * z**j for j in range(degree + 1)) - h(z)))
            for z in (zmax * i / 4000 for i in range(1, 4001)))
print("largest relative error of the formula:", mp.nstr(worst, 3))
