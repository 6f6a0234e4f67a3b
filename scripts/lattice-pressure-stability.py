#!/usr/bin/env python3
"""Linear stability of a simple cubic particle lattice under the symmetric pressure gradient.

Eq. 24's corrector (ISPH `seed`) accelerates a particle by -(1/rho0) sum_b V_b (p_a + p_b) grad W_ab.
Under a uniform pressure p the part 2 p sum_b V_b grad W_ab is zero on the lattice and, for a
small displacement field xi_b = xi exp(i k.r_b), equal to 2 p M(k) xi with

    M(k) = sum_b V_b H(r_b) (1 - cos k.r_b),   H = the Hessian of W,

so a mode grows where M(k) has a negative eigenvalue lambda, at the rate
sigma = sqrt(2 p |lambda| / rho0) / dr (lambda in units of 1/dr^2, V = dr^3). Nothing in the
pressure equation resists it: at the zone boundary the SPH divergence and the kernel sum do not
see the displacement. docs/isph.md ("Why eq. 24 cannot hold the `seed` tank still").

Usage: lattice-pressure-stability.py [PRESSURE_PA DR_M]   (default 2452 Pa, 0.025 m: the still
tank's mid-depth at dr = H/20)
"""
import itertools
import math
import sys

import numpy as np


def cubic(q):  # M4 spline, support 2h, times pi h^3; returns W', W'' in units of 1/h
    if q >= 2:
        return 0.0, 0.0
    if q < 1:
        return (-3 * q + 2.25 * q * q) / math.pi, (-3 + 4.5 * q) / math.pi
    t = 2 - q
    return -0.75 * t * t / math.pi, 1.5 * t / math.pi


def wendland(q):  # Wendland C2, support 2h
    if q >= 2:
        return 0.0, 0.0
    s, t = 21 / (16 * math.pi), 1 - q / 2
    return s * (-5 * q * t ** 3), s * (-5 * t ** 3 + 7.5 * q * t * t)


def quartic(q):  # the paper's quartic spline, support 2.5h
    s = 1 / (20 * math.pi)
    d1 = d2 = 0.0
    for a, c in ((2.5, 1), (1.5, -5), (0.5, 10)):
        if q < a:
            d1 += c * -4 * (a - q) ** 3
            d2 += c * 12 * (a - q) ** 2
    return s * d1, s * d2


KERNELS = {"cubic": (cubic, 2.0), "wendland": (wendland, 2.0), "quartic": (quartic, 2.5)}


def smallest_eigenvalue(kernel, alpha, samples=13):
    """min over k of the smallest eigenvalue of M(k), dr = 1, and the k (in units of pi/dr)."""
    f, support = KERNELS[kernel]
    h = alpha
    m = int(math.ceil(support * h))
    offsets, hessians = [], []
    for o in itertools.product(range(-m, m + 1), repeat=3):
        r = math.sqrt(sum(c * c for c in o))
        if r == 0 or r / h >= support:
            continue
        d1, d2 = f(r / h)
        d1, d2 = d1 / h ** 4, d2 / h ** 5  # the 1/h^3 of the normalisation and 1/h, 1/h^2
        e = np.array(o, dtype=float) / r
        hessians.append(d2 * np.outer(e, e) + d1 / r * (np.eye(3) - np.outer(e, e)))
        offsets.append(np.array(o, dtype=float))
    best = (math.inf, None)
    grid = np.linspace(0, math.pi, samples)
    for k in itertools.product(grid, repeat=3):
        if not any(k):
            continue
        kv = np.array(k)
        M = sum(H * (1 - math.cos(kv @ o)) for o, H in zip(offsets, hessians))
        lam = np.linalg.eigvalsh(M)[0]
        if lam < best[0]:
            best = (lam, kv / math.pi)
    return best


def main():
    p = float(sys.argv[1]) if len(sys.argv) > 1 else 2452.0
    dr = float(sys.argv[2]) if len(sys.argv) > 2 else 0.025
    rho0 = 1000.0
    print(f"uniform pressure {p:g} Pa, dr = {dr:g} m")
    print("kernel    alpha  min eigenvalue of M(k) [1/dr^2]  at k [pi/dr]     growth rate")
    for kernel, alphas in (("cubic", (1.0, 1.5, 2.0)), ("wendland", (1.0, 1.5, 2.0)),
                           ("quartic", (1.5,))):
        for alpha in alphas:
            lam, k = smallest_eigenvalue(kernel, alpha)
            rate = math.sqrt(2 * p * -lam / rho0) / dr if lam < 0 else 0.0
            verdict = f"{rate:.1f} 1/s" if lam < -1e-9 else "none (stable)"
            print(f"{kernel:9s} {alpha:5.2f}  {lam:+.4f}                          "
                  f"{np.round(k, 3)}  {verdict}")


if __name__ == "__main__":
    main()
