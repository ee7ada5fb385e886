# SPDX-License-Identifier: MIT
"""Exact solution of the Riemann problem for an ideal gas (Toro, Riemann Solvers and Numerical Methods for Fluid
Dynamics, 3rd ed., ch. 4): the star pressure from Newton iterations on f(p) = f_L(p) + f_R(p) + u_R - u_L = 0
(eqs. 4.5-4.7), then sampling the wave pattern at x/t (section 4.5)."""
import numpy as np


def _f(p, rho, P, c, g):
    """Toro eqs. 4.6-4.7: the velocity change across a shock (p > P) or a rarefaction, and its derivative."""
    if p > P:
        A, B = 2 / ((g + 1) * rho), (g - 1) / (g + 1) * P
        s = np.sqrt(A / (p + B))
        return (p - P) * s, s * (1 - 0.5 * (p - P) / (p + B))
    r = (p / P) ** ((g - 1) / (2 * g))
    return 2 * c / (g - 1) * (r - 1), r / (rho * c) / (p / P)  # f_K' = (p/P)^(-(g+1)/2g) / (rho c)


def star_state(left, right, g):
    (rl, ul, pl), (rr, ur, pr) = left, right
    cl, cr = np.sqrt(g * pl / rl), np.sqrt(g * pr / rr)
    p = max(1e-12, 0.5 * (pl + pr) - 0.125 * (ur - ul) * (rl + rr) * (cl + cr))  # primitive-variable guess (4.47)
    for _ in range(100):
        fl, dl = _f(p, rl, pl, cl, g)
        fr, dr = _f(p, rr, pr, cr, g)
        dp = (fl + fr + ur - ul) / (dl + dr)
        p_new = max(1e-12, p - dp)
        if abs(p_new - p) < 1e-12 * (p_new + p):
            p = p_new
            break
        p = p_new
    fl, _ = _f(p, rl, pl, cl, g)
    fr, _ = _f(p, rr, pr, cr, g)
    return p, 0.5 * (ul + ur) + 0.5 * (fr - fl)


def sample(left, right, g, xi):
    """(rho, u, P) at the similarity coordinates xi = x / t (array)."""
    (rl, ul, pl), (rr, ur, pr) = left, right
    cl, cr = np.sqrt(g * pl / rl), np.sqrt(g * pr / rr)
    ps, us = star_state(left, right, g)
    gm, gp = (g - 1) / (g + 1), (g + 1) / (2 * g)
    out = np.zeros((3, len(xi)))
    for i, s in enumerate(np.asarray(xi, float)):
        if s <= us:  # left of the contact
            if ps > pl:  # left shock
                S = ul - cl * np.sqrt(gp * ps / pl + (g - 1) / (2 * g))
                st = (rl * (ps / pl + gm) / (gm * ps / pl + 1), us, ps)
                out[:, i] = (rl, ul, pl) if s < S else st
            else:  # left rarefaction
                cs = cl * (ps / pl) ** ((g - 1) / (2 * g))
                if s < ul - cl:
                    out[:, i] = (rl, ul, pl)
                elif s > us - cs:
                    out[:, i] = (rl * (ps / pl) ** (1 / g), us, ps)
                else:
                    u = 2 / (g + 1) * (cl + (g - 1) / 2 * ul + s)
                    c = 2 / (g + 1) * (cl + (g - 1) / 2 * (ul - s))
                    out[:, i] = (rl * (c / cl) ** (2 / (g - 1)), u, pl * (c / cl) ** (2 * g / (g - 1)))
        else:  # right of the contact
            if ps > pr:  # right shock
                S = ur + cr * np.sqrt(gp * ps / pr + (g - 1) / (2 * g))
                st = (rr * (ps / pr + gm) / (gm * ps / pr + 1), us, ps)
                out[:, i] = (rr, ur, pr) if s > S else st
            else:  # right rarefaction
                cs = cr * (ps / pr) ** ((g - 1) / (2 * g))
                if s > ur + cr:
                    out[:, i] = (rr, ur, pr)
                elif s < us + cs:
                    out[:, i] = (rr * (ps / pr) ** (1 / g), us, ps)
                else:
                    u = 2 / (g + 1) * (-cr + (g - 1) / 2 * ur + s)
                    c = 2 / (g + 1) * (cr - (g - 1) / 2 * (ur - s))
                    out[:, i] = (rr * (c / cr) ** (2 / (g - 1)), u, pr * (c / cr) ** (2 * g / (g - 1)))
    return out
