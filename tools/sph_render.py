# SPDX-License-Identifier: MIT
"""SPH interpolation of particle fields onto a grid, as splash renders them (Price 2007, PASA 24, 159):

    A(r) = sum_b (m_b / rho_b) A_b W(|r - r_b|, h_b)

with the M4 cubic spline W = sigma_d / h^d f(q), support q < 2, f = 1 - 1.5 q^2 + 0.75 q^3 (q < 1),
0.25 (2 - q)^3 (1 <= q < 2); sigma_2 = 10 / (7 pi), sigma_3 = 1 / pi.  2D data are rendered directly; 3D data on the
cross-section z = z0 (the 3D kernel evaluated in that plane).  With normalise=True the sum is divided by
sum_b (m_b / rho_b) W, which removes the edge deficit of open boundaries (splash's "normalised" interpolation).
"""
import numpy as np

SIGMA = {1: 2.0 / 3.0, 2: 10.0 / (7.0 * np.pi), 3: 1.0 / np.pi}


def cubic(q):
    f = np.zeros_like(q)
    a = q < 1
    b = (q >= 1) & (q < 2)
    f[a] = 1 - 1.5 * q[a] ** 2 + 0.75 * q[a] ** 3
    f[b] = 0.25 * (2 - q[b]) ** 3
    return f


def render(pos, h, weight, values, extent, npix, dim=2, z0=0.0, periodic=(False, False), normalise=False):
    """values: one array (N) or several (N x k); weight = m/rho; extent = (x0, x1, y0, y1).  Returns (ny, nx[, k])."""
    x0, x1, y0, y1 = extent
    nx, ny = npix
    dx, dy = (x1 - x0) / nx, (y1 - y0) / ny
    vals = np.atleast_2d(np.asarray(values, float).T).T
    grid = np.zeros((ny, nx, vals.shape[1]))
    norm = np.zeros((ny, nx))
    gx = x0 + (np.arange(nx) + 0.5) * dx
    gy = y0 + (np.arange(ny) + 0.5) * dy
    Lx, Ly = x1 - x0, y1 - y0
    for b in range(len(h)):
        hb = h[b]
        zterm = (pos[b, 2] - z0) ** 2 if dim == 3 else 0.0
        if zterm >= (2 * hb) ** 2:
            continue
        shifts_x = [0.0, -Lx, Lx] if periodic[0] else [0.0]
        shifts_y = [0.0, -Ly, Ly] if periodic[1] else [0.0]
        for sx in shifts_x:
            for sy in shifts_y:
                xb, yb = pos[b, 0] + sx, pos[b, 1] + sy
                i0, i1 = np.searchsorted(gx, [xb - 2 * hb, xb + 2 * hb])
                j0, j1 = np.searchsorted(gy, [yb - 2 * hb, yb + 2 * hb])
                if i0 >= i1 or j0 >= j1:
                    continue
                r2 = (gx[i0:i1][None, :] - xb) ** 2 + (gy[j0:j1][:, None] - yb) ** 2 + zterm
                w = SIGMA[dim] / hb**dim * cubic(np.sqrt(r2) / hb) * weight[b]
                grid[j0:j1, i0:i1, :] += w[:, :, None] * vals[b]
                norm[j0:j1, i0:i1] += w
    if normalise:
        grid /= np.where(norm > 0, norm, 1.0)[:, :, None]
    return grid[:, :, 0] if np.ndim(values) == 1 else grid
