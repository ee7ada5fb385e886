#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""1D profiles (rho, v_x, P, u; B_y for MHD) of a snapshot or final.csv against x, with the exact Riemann solution
or a reference table.

    tools/plot_profile.py out/sod1d/snapshot_0002.hdf5 --exact sod -o docs/figures/sod1d.png
    tools/plot_profile.py out/bw/final.csv --reference tests/data/brio_wu_gamma2_t0.1_athena_N10000.csv -o bw.png

--exact sod|LEFT/RIGHT takes the states as "rho,v,P/rho,v,P" (the discontinuity at x = 0), gamma from the
snapshot's Physics:gamma unless --gamma is given.  The reference CSV needs a column x and any of rho, vx, P, u, By.
Needs python3-numpy, python3-matplotlib (and python3-h5py for snapshots).
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import exact_riemann  # noqa: E402
from snapshot import load  # noqa: E402

STATES = {"sod": ((1.0, 0.0, 1.0), (0.125, 0.0, 0.1))}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("input", help="snapshot (.hdf5) or final.csv")
    ap.add_argument("--exact", help="sod, or LEFT/RIGHT as 'rho,v,P/rho,v,P'")
    ap.add_argument("--gamma", type=float)
    ap.add_argument("--reference", help="CSV with x and some of rho, vx, P, u, By")
    ap.add_argument("--xlim", type=float, nargs=2, default=(-0.5, 0.5))
    ap.add_argument("-o", "--output", default="profile.png")
    args = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = load(args.input)
    free = s.free()
    x = s.pos[free, 0]
    panels = [("rho", r"$\rho$", s["Density"][free]), ("vx", r"$v_x$", s["Velocities"][free][:, 0]),
              ("P", r"$P$", s["Pressures"][free]), ("u", r"$u$", s["InternalEnergy"][free])]
    if "MagneticField" in s:
        panels.append(("By", r"$B_y$", s["MagneticField"][free][:, 1]))
    fig, axes = plt.subplots(1, len(panels), figsize=(3.2 * len(panels), 3.0), constrained_layout=True)
    exact = None
    if args.exact:
        left, right = STATES.get(args.exact) or [tuple(map(float, p.split(","))) for p in args.exact.split("/")]
        g = args.gamma or float(s.parameters.get("Physics:gamma", "nan"))
        if not np.isfinite(g) or not np.isfinite(s.time) or s.time <= 0:
            sys.exit("plot_profile.py: --exact needs gamma (--gamma or the snapshot's) and a time > 0")
        xe = np.linspace(*args.xlim, 2000)
        rho, v, P = exact_riemann.sample(left, right, g, xe / s.time)
        exact = {"rho": rho, "vx": v, "P": P, "u": P / ((g - 1) * rho)}
    ref = np.genfromtxt(args.reference, delimiter=",", names=True) if args.reference else None
    for ax, (key, label, val) in zip(axes, panels):
        ax.plot(x, val, ".", ms=2.5, color="C0", label="spmhd")
        if exact is not None and key in exact:
            ax.plot(xe, exact[key], "-", lw=1, color="k", label="exact")
        if ref is not None and key in ref.dtype.names:
            ax.plot(ref["x"], ref[key], "-", lw=1, color="C3", label="reference")
        ax.set_xlim(*args.xlim)
        ax.set_xlabel("x")
        ax.set_title(label)
    axes[0].legend(fontsize=8, frameon=False)
    fig.suptitle(f"{os.path.basename(args.input)}, t = {s.time:.4g}, N = {free.sum()}", fontsize=9)
    fig.savefig(args.output, dpi=110)
    print(f"plot_profile.py: wrote {args.output}")


if __name__ == "__main__":
    main()
