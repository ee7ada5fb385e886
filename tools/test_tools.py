#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Self-test of tools/: the exact Riemann solver against Toro's Table 4.2 (tests 1 and 3), and the SPH rendering of
a uniform periodic lattice (density 1 to 1e-3, normalised rendering 1 to 1e-12).  Exit status 1 on failure."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import exact_riemann  # noqa: E402
from sph_render import render  # noqa: E402


def check(name, ok, detail):
    print(f"  {name}: {detail} {'ok' if ok else 'FAIL'}")
    return ok


def main():
    good = True
    # Toro, Table 4.2: test 1 (Sod) p* = 0.30313, u* = 0.92745; test 3 p* = 460.894, u* = 19.5975
    for (left, right, p_ref, u_ref) in [((1, 0, 1), (0.125, 0, 0.1), 0.30313, 0.92745),
                                        ((1, 0, 1000), (1, 0, 0.01), 460.894, 19.5975)]:
        p, u = exact_riemann.star_state(left, right, 1.4)
        good &= check("star state", abs(p / p_ref - 1) < 1e-4 and abs(u / u_ref - 1) < 1e-4, f"p* {p:.6g}, u* {u:.6g}")
    rho, v, P = exact_riemann.sample((1, 0, 1), (0.125, 0, 0.1), 1.4, np.array([-2.0, 0.5, 1.5, 2.0]))
    good &= check("far states and the shocked plateau", np.allclose(rho[[0, 3]], [1, 0.125]) and abs(P[2] - 0.30313) < 1e-4,
                  f"rho {rho}, P {P}")
    # a uniform periodic 2D lattice: rho = sum_b (m_b/rho_b) rho_b W = 1 in the interior of every pixel
    n = 32
    dx = 1.0 / n
    g = (np.arange(n) + 0.5) * dx
    X, Y = np.meshgrid(g, g)
    pos = np.column_stack([X.ravel(), Y.ravel(), np.zeros(n * n)])
    h = np.full(n * n, 1.2 * dx)
    w = np.full(n * n, dx * dx)
    img = render(pos, h, w, np.ones(n * n), (0, 1, 0, 1), (64, 64), periodic=(True, True))
    good &= check("uniform density", np.abs(img - 1).max() < 1e-3, f"max |rho - 1| {np.abs(img - 1).max():.2e}")
    img = render(pos, h, w, np.ones(n * n), (0, 1, 0, 1), (64, 64), periodic=(False, False), normalise=True)
    good &= check("normalised rendering", np.abs(img - 1).max() < 1e-12, f"max |A - 1| {np.abs(img - 1).max():.2e}")
    sys.exit(0 if good else 1)


if __name__ == "__main__":
    main()
