#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Rendered maps of a 2D snapshot (or the z = z0 cross-section of a 3D one) by SPH interpolation onto a grid, as
splash does (tools/sph_render.py): density, pressure, |B| and div B (the last two for MHD).

    tools/plot_map.py out/orszag_tang/snapshot_0005.hdf5 -o docs/figures/orszag_tang.png
    tools/plot_map.py SNAP --fields density,divB --npix 400 --z0 0.0

Fields: density, pressure, u, vmag, B (|B|), divB (h |div B| / |B|, Tricco & Price 2012), alpha.
Needs python3-numpy, python3-matplotlib, python3-h5py.
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from snapshot import load  # noqa: E402
from sph_render import render  # noqa: E402


def particle_values(s, name):
    B = s["MagneticField"] if "MagneticField" in s else None
    if name == "density":
        return s["Density"], r"$\rho$"
    if name == "pressure":
        return s["Pressures"], r"$P$"
    if name == "u":
        return s["InternalEnergy"], r"$u$"
    if name == "vmag":
        return np.linalg.norm(s["Velocities"], axis=1), r"$|v|$"
    if name == "alpha":
        return s["ViscosityParameters"], r"$\alpha$"
    if B is None:
        sys.exit(f"plot_map.py: field '{name}' needs an MHD snapshot")
    Bmag = np.linalg.norm(B, axis=1)
    if name == "B":
        return Bmag, r"$|B|$"
    if name == "divB":
        return s["SmoothingLength"] * np.abs(s["MagneticDivergences"]) / np.maximum(Bmag, 1e-30), r"$h|\nabla\cdot B|/|B|$"
    sys.exit(f"plot_map.py: unknown field '{name}'")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("snapshot")
    ap.add_argument("--fields", default=None, help="comma-separated (default: density,pressure[,B,divB])")
    ap.add_argument("--npix", type=int, default=256, help="pixels along x")
    ap.add_argument("--z0", type=float, default=None, help="3D: the cross-section (default: the box centre)")
    ap.add_argument("--dpi", type=int, default=110)
    ap.add_argument("-o", "--output", default="map.png")
    args = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    s = load(args.snapshot)
    if s.dim < 2:
        sys.exit("plot_map.py: needs a 2D or 3D snapshot (use plot_profile.py in 1D)")
    mhd = "MagneticField" in s
    fields = args.fields.split(",") if args.fields else ["density", "pressure"] + (["B", "divB"] if mhd else [])
    lo, size = s.box_lo, s.box_size
    extent = (lo[0], lo[0] + size[0], lo[1], lo[1] + size[1])
    ny = max(1, int(round(args.npix * size[1] / size[0])))
    periodic = (bool(s.periodic[0]), bool(s.periodic[1]))
    z0 = args.z0 if args.z0 is not None else (lo[2] + 0.5 * size[2] if s.dim == 3 else 0.0)
    weight = s["Masses"] / s["Density"]
    pos = s.fields["Coordinates"] + lo  # N x 3
    vals, labels = zip(*(particle_values(s, f) for f in fields))
    grids = render(pos, s["SmoothingLength"], weight, np.column_stack(vals), extent, (args.npix, ny), dim=s.dim, z0=z0,
                   periodic=periodic)
    fig, axes = plt.subplots(1, len(fields), figsize=(3.6 * len(fields), 3.4 * ny / args.npix + 0.4),
                             constrained_layout=True, squeeze=False)
    for k, (ax, label) in enumerate(zip(axes[0], labels)):
        im = ax.imshow(grids[:, :, k], origin="lower", extent=extent, cmap="inferno" if fields[k] != "divB" else "viridis")
        ax.set_title(label)
        ax.set_xticks([])
        ax.set_yticks([])
        fig.colorbar(im, ax=ax, shrink=0.8)
    where = f", z = {z0:.3g}" if s.dim == 3 else ""
    fig.suptitle(f"{os.path.basename(args.snapshot)}, t = {s.time:.4g}{where}", fontsize=9)
    fig.savefig(args.output, dpi=args.dpi)
    print(f"plot_map.py: wrote {args.output}")


if __name__ == "__main__":
    main()
