#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Time series from one or more runs' globals.csv: the energies, the relative total-energy error and, for MHD runs,
the div B measure.

    tools/plot_globals.py out/orszag_tang -o docs/figures/orszag_tang_globals.png
    tools/plot_globals.py out/ot_none out/ot_varspeed --labels none,varspeed -o divb.png

Needs python3-numpy, python3-matplotlib.
"""
import argparse
import os

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", help="output directories (or globals.csv files)")
    ap.add_argument("--labels", help="comma-separated, one per run")
    ap.add_argument("-o", "--output", default="globals.png")
    args = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = args.labels.split(",") if args.labels else [os.path.basename(os.path.normpath(r)) for r in args.runs]
    tables = [np.genfromtxt(r if r.endswith(".csv") else os.path.join(r, "globals.csv"), delimiter=",", names=True)
              for r in args.runs]
    mhd = all("divB_mean" in t.dtype.names for t in tables)
    ncol = 3 if mhd else 2
    fig, axes = plt.subplots(1, ncol, figsize=(4.2 * ncol, 3.2), constrained_layout=True)
    for k, (t, label) in enumerate(zip(tables, labels)):
        c = f"C{k}"
        names = [n for n in ("ekin", "etherm", "emag") if n in t.dtype.names]
        for n, ls in zip(names, ("-", "--", ":")):
            axes[0].plot(t["t"], t[n], ls, color=c, label=f"{label} {n}" if len(tables) > 1 else n)
        axes[1].semilogy(t["t"], np.abs(t["etot"] - t["etot"][0]) / abs(t["etot"][0]) + 1e-17, color=c, label=label)
        if mhd:
            axes[2].semilogy(t["t"], t["divB_mean"], color=c, label=label)
    axes[0].set_title("energies")
    axes[1].set_title(r"$|E - E_0| / |E_0|$")
    if mhd:
        axes[2].set_title(r"mean $h|\nabla\cdot B|/|B|$")
    for ax in axes:
        ax.set_xlabel("t")
    axes[0].legend(fontsize=7, frameon=False)
    if len(tables) > 1:
        axes[1].legend(fontsize=7, frameon=False)
    fig.savefig(args.output, dpi=110)
    print(f"plot_globals.py: wrote {args.output}")


if __name__ == "__main__":
    main()
