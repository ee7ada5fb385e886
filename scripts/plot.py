#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Plots of the spmhd example drivers' output (DIR/final.csv, DIR/globals.csv); PNG files are written into DIR.

  scripts/plot.py shock-tube DIR [--reference FILE] [--gamma G]
      rho, vx, vy, By, P and u against x, the particles as points, a reference solution (a CSV with '#' comment
      lines and a header naming the columns x rho P vx vy vz Bx By Bz, e.g. an Athena++ run) as a line.
  scripts/plot.py orszag-tang DIR
      the density map at the end: the particles binned onto a grid (mean rho per cell) and shown as an image.
  scripts/plot.py current-loop DIR
      emag(t)/emag(0) from globals.csv, and a map of |B| at the end.
  scripts/plot.py divb DIR1 DIR2 ... [--out DIR]
      the div B measure (mean and max of h|div B|/|B|) and emag/emag(0) against t, one curve per run directory,
      e.g. one div_advection or orszag_tang run per --divb scheme (Tricco & Price 2012, figs. of "when cleaning
      attacks"); writes divb_schemes.png.
  scripts/plot.py whistler DIR [--etah ETA --va VA]
      the Hall-MHD dispersion relation v(k) = sqrt((eta_H k/2)^2 + v_A^2) +- eta_H k/2 as two curves (whistler,
      ion-cyclotron) with the measured phase speeds of DIR/dispersion.csv on them, and their relative errors;
      eta_H and v_A are recovered from the file's analytic column (v_w - v_ic = eta_H k, v_w v_ic = v_A^2)
      unless given; writes dispersion.png.
  scripts/plot.py c-shock DIR
      rho, vx and By of the particles against x with the ODE profile (final.csv's rho_exact, vx_exact,
      By_exact), and the relative deviation of each; writes c_shock.png.
  scripts/plot.py damping DIR1 DIR2 ... [--out DIR]
      the amplitude of the damped Alfven wave (damped_alfven's damping.csv) against t on a log axis, measured
      (points) and exp(-eta k^2 t/2) (line), one pair per run directory; writes damping.png.

Needs Python 3 with numpy and matplotlib (Debian: python3-numpy python3-matplotlib).
"""
import argparse
import os
import re
import sys

try:
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # the contract: say what to install, exit 1
    # A python3 earlier in PATH (pyenv, a venv) does not see Debian's packages: try the system interpreter once.
    system = "/usr/bin/python3"
    if os.path.realpath(sys.executable) != os.path.realpath(system) and os.access(system, os.X_OK) \
            and not os.environ.get("SPMHD_PLOT_REEXEC"):
        os.environ["SPMHD_PLOT_REEXEC"] = "1"
        os.execv(system, [system, os.path.abspath(__file__)] + sys.argv[1:])
    sys.stderr.write(f"plot.py: {e}\nInstall the dependencies with:\n"
                     "  apt-get install python3-numpy python3-matplotlib\n")
    sys.exit(1)


def read_csv(path):
    """Columns of a comma-separated file with one header line after any '#' comment lines, as a dict of arrays."""
    with open(path) as f:
        lines = [ln for ln in f if ln.strip() and not ln.lstrip().startswith("#")]
    if len(lines) < 2:
        raise ValueError(f"{path}: no data rows")
    names = [n.strip() for n in lines[0].split(",")]
    data = np.loadtxt(lines[1:], delimiter=",", ndmin=2)
    if data.shape[1] != len(names):
        raise ValueError(f"{path}: {data.shape[1]} columns but {len(names)} names")
    return {n: data[:, i] for i, n in enumerate(names)}


def header_gamma(path):
    """gamma from a '# ... gamma = G' comment line of a reference file, or None."""
    with open(path) as f:
        for ln in f:
            if not ln.startswith("#"):
                break
            m = re.search(r"\bgamma\s*=\s*([0-9.eE+-]+)", ln)
            if m:
                return float(m.group(1))
    return None


def need(cols, names, path):
    missing = [n for n in names if n not in cols]
    if missing:
        raise ValueError(f"{path}: missing column(s) {', '.join(missing)}")


def savefig(fig, path):
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {path}")


def shock_tube(args):
    path = os.path.join(args.dir, "final.csv")
    p = read_csv(path)
    need(p, ["x", "rho", "P", "u", "vx"], path)
    ref = None
    if args.reference:
        ref = read_csv(args.reference)
        need(ref, ["x", "rho", "P", "vx"], args.reference)
        gamma = args.gamma if args.gamma else header_gamma(args.reference)
        if gamma and gamma != 1:
            ref["u"] = ref["P"] / ((gamma - 1) * ref["rho"])
    panels = [("rho", r"$\rho$"), ("vx", r"$v_x$"), ("vy", r"$v_y$"), ("By", r"$B_y$"), ("P", r"$P$"), ("u", r"$u$")]
    fig, axes = plt.subplots(2, 3, figsize=(13, 7), sharex=True)
    for ax, (name, label) in zip(axes.flat, panels):
        if name in p:
            ax.plot(p["x"], p[name], ".", ms=2, color="C0", label="spmhd")
        else:
            ax.text(0.5, 0.5, f"no {name} column", transform=ax.transAxes, ha="center")
        if ref is not None and name in ref:
            ax.plot(ref["x"], ref[name], "-", lw=1, color="k", label="reference")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("x")
    axes.flat[0].legend(loc="best", fontsize=8)
    fig.suptitle(f"shock tube: {args.dir}")
    savefig(fig, os.path.join(args.dir, "shock_tube.png"))


def binned_map(x, y, q, nbins, extent):
    """Mean of q over the particles in each cell of an nbins x nbins grid (NaN where a cell is empty)."""
    rng = [[extent[0], extent[1]], [extent[2], extent[3]]]
    s, _, _ = np.histogram2d(x, y, bins=nbins, range=rng, weights=q)
    c, _, _ = np.histogram2d(x, y, bins=nbins, range=rng)
    with np.errstate(invalid="ignore", divide="ignore"):
        return (s / c).T  # imshow wants rows = y


def grid_bins(n, lx, ly, spacings=1.5):
    """Cells of `spacings` mean particle spacings (so that few are empty in rarefactions): (nx, ny)."""
    dx = np.sqrt(lx * ly / max(n, 1)) * spacings
    return max(8, int(lx / dx)), max(8, int(ly / dx))


def orszag_tang(args):
    path = os.path.join(args.dir, "final.csv")
    p = read_csv(path)
    need(p, ["x", "y", "rho"], path)
    if "z" in p:  # a 3D slab: every layer carries the same 2D flow
        print("3D slab: projecting all layers onto (x, y)")
    extent = (0.0, 1.0, 0.0, 1.0)
    nb = grid_bins(len(p["x"]) / (len(np.unique(np.round(p["z"], 9))) if "z" in p else 1), 1, 1, 2.5)
    img = binned_map(p["x"], p["y"], p["rho"], nb, extent)
    fig, axes = plt.subplots(1, 2, figsize=(13, 6))
    im = axes[0].imshow(img, origin="lower", extent=extent, cmap="inferno", interpolation="nearest")
    fig.colorbar(im, ax=axes[0], label=r"$\rho$", shrink=0.85)
    axes[0].set_title(r"density (binned, mean $\rho$ per cell)")
    # markers about one particle spacing across: the panel is ~5 in = 360 pt wide
    n2d = len(p["x"]) / (len(np.unique(np.round(p["z"], 9))) if "z" in p else 1)
    size = (1.3 * 360.0 / np.sqrt(n2d)) ** 2
    order = np.argsort(p["rho"])  # dense particles on top
    sc = axes[1].scatter(p["x"][order], p["y"][order], c=p["rho"][order], s=size, marker="s", cmap="inferno",
                         linewidths=0)
    fig.colorbar(sc, ax=axes[1], label=r"$\rho$", shrink=0.85)
    axes[1].set_title("density (particles)")
    for ax in axes:
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.set_aspect("equal")
        ax.set_xlabel("x")
        ax.set_ylabel("y")
    t = final_time(args.dir)
    fig.suptitle(f"Orszag-Tang vortex, N = {len(p['x'])}" + (f", t = {t:g}" if t is not None else ""))
    savefig(fig, os.path.join(args.dir, "orszag_tang_rho.png"))


def final_time(d):
    try:
        g = read_csv(os.path.join(d, "globals.csv"))
        return float(g["t"][-1])
    except (OSError, ValueError, KeyError):
        return None


def current_loop(args):
    gpath = os.path.join(args.dir, "globals.csv")
    g = read_csv(gpath)
    need(g, ["t", "emag"], gpath)
    path = os.path.join(args.dir, "final.csv")
    p = read_csv(path)
    need(p, ["x", "y", "Bx", "By"], path)
    absB = np.sqrt(p["Bx"] ** 2 + p["By"] ** 2 + (p["Bz"] ** 2 if "Bz" in p else 0))
    fig, axes = plt.subplots(1, 2, figsize=(15, 5), gridspec_kw={"width_ratios": [1, 1.6]})
    axes[0].plot(g["t"], g["emag"] / g["emag"][0], "-", color="C0")
    axes[0].set_xlabel("t")
    axes[0].set_ylabel(r"$E_{\rm mag}(t) / E_{\rm mag}(0)$")
    axes[0].grid(alpha=0.3)
    axes[0].ticklabel_format(axis="y", useOffset=False)
    axes[0].set_title(f"magnetic energy: {g['emag'][-1] / g['emag'][0]:.6f} of the initial at t = {g['t'][-1]:g}")
    extent = (-1.0, 1.0, -0.5, 0.5)
    nlayers = len(np.unique(np.round(p["z"], 9))) if "z" in p else 1
    nbx, nby = grid_bins(len(p["x"]) / nlayers, 2, 1)
    rng = [[extent[0], extent[1]], [extent[2], extent[3]]]
    s, _, _ = np.histogram2d(p["x"], p["y"], bins=(nbx, nby), range=rng, weights=absB)
    c, _, _ = np.histogram2d(p["x"], p["y"], bins=(nbx, nby), range=rng)
    with np.errstate(invalid="ignore", divide="ignore"):
        img = (s / c).T
    im = axes[1].imshow(img, origin="lower", extent=extent, cmap="viridis", interpolation="nearest",
                        vmin=0, vmax=max(1e-3, np.nanmax(img)))
    fig.colorbar(im, ax=axes[1], label="|B|", shrink=0.85)
    circle = plt.Circle((0, 0), 0.3, fill=False, color="w", ls="--", lw=0.8)  # the exact loop at integer t
    axes[1].add_patch(circle)
    axes[1].set_aspect("equal")
    axes[1].set_xlabel("x")
    axes[1].set_ylabel("y")
    axes[1].set_title("|B| at the end (dashed: r = 0.3)")
    savefig(fig, os.path.join(args.dir, "current_loop.png"))


def divb_schemes(args):
    """div B measure (mean, max of h|div B|/|B|) and E_mag/E_mag(0) against t, one line per run directory (scheme),
    as Tricco & Price (2012) and Tricco, Price & Bate (2016) show them."""
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    for d in args.dirs:
        gpath = os.path.join(d, "globals.csv")
        g = read_csv(gpath)
        need(g, ["t", "emag", "divB_mean", "divB_max"], gpath)
        label = os.path.basename(os.path.normpath(d))
        axes[0].semilogy(g["t"], np.maximum(g["divB_mean"], 1e-16), label=label)
        axes[1].semilogy(g["t"], np.maximum(g["divB_max"], 1e-16), label=label)
        axes[2].plot(g["t"], g["emag"] / g["emag"][0], label=label)
    for ax, name in zip(axes, [r"mean $h|\nabla\cdot B|/|B|$", r"max $h|\nabla\cdot B|/|B|$",
                               r"$E_{\rm mag}/E_{\rm mag}(0)$"]):
        ax.set_xlabel("t")
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    axes[2].legend(fontsize=8)
    savefig(fig, os.path.join(args.out, "divb_schemes.png"))


def whistler(args):
    path = os.path.join(args.dir, "dispersion.csv")
    with open(path) as f:  # the branch column is text: read it by hand
        rows = [ln.strip().split(",") for ln in f if ln.strip()]
    names = rows[0]
    need(dict.fromkeys(names), ["k", "branch", "v_measured", "v_analytic"], path)
    col = {n: i for i, n in enumerate(names)}
    data = {}
    for r in rows[1:]:
        data.setdefault(r[col["branch"]], []).append(
            (float(r[col["k"]]), float(r[col["v_measured"]]), float(r[col["v_analytic"]])))
    if not data:
        raise ValueError(f"{path}: no data rows")
    eta_h, va = args.etah, args.va
    if eta_h is None or va is None:  # from a k that has both branches: v_w - v_ic = eta_H k, v_w v_ic = v_A^2
        w = {k: va_ for k, _, va_ in data.get("whistler", [])}
        ic = {k: va_ for k, _, va_ in data.get("ion-cyclotron", [])}
        both = sorted(set(w) & set(ic))
        if not both:
            raise ValueError(f"{path}: need both branches at one k to recover eta_H and v_A (or give --etah, --va)")
        k0 = both[0]
        eta_h = (w[k0] - ic[k0]) / k0 if eta_h is None else eta_h
        va = np.sqrt(w[k0] * ic[k0]) if va is None else va
    kmax = 1.15 * max(k for rows_ in data.values() for k, _, _ in rows_)
    k = np.linspace(1e-3, kmax, 400)
    root = np.sqrt((eta_h * k / 2) ** 2 + va ** 2)
    fig, axes = plt.subplots(1, 2, figsize=(13, 5))
    axes[0].plot(k, root + abs(eta_h) * k / 2, "-", color="C0", label="whistler (exact)")
    axes[0].plot(k, root - abs(eta_h) * k / 2, "-", color="C1", label="ion-cyclotron (exact)")
    axes[0].axhline(va, color="0.6", ls=":", lw=1, label=r"$v_A$")
    for branch, colour in (("whistler", "C0"), ("ion-cyclotron", "C1")):
        if branch not in data:
            continue
        kk, vm, van = (np.array(c) for c in zip(*data[branch]))
        axes[0].plot(kk, vm, "o", mfc="none", color=colour, ms=8, label=f"{branch} (spmhd)")
        axes[1].plot(kk, (vm - van) / van, "o-", color=colour, label=branch)
    axes[0].set_xlabel("k")
    axes[0].set_ylabel("phase speed")
    axes[0].set_title(rf"Hall MHD, $\eta_H$ = {eta_h:g}, $v_A$ = {va:g}")
    axes[0].legend(fontsize=8)
    axes[1].axhline(0, color="k", lw=0.8)
    for lim in (-0.03, 0.03):
        axes[1].axhline(lim, color="r", ls="--", lw=0.8)
    axes[1].set_xlabel("k")
    axes[1].set_ylabel(r"$(v - v_{\rm exact}) / v_{\rm exact}$")
    axes[1].set_title("relative error (dashed: the 3% test bound)")
    axes[1].legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    savefig(fig, os.path.join(args.dir, "dispersion.png"))


def c_shock(args):
    path = os.path.join(args.dir, "final.csv")
    p = read_csv(path)
    need(p, ["x", "rho", "vx", "By", "rho_exact", "vx_exact", "By_exact"], path)
    order = np.argsort(p["x"])
    p = {n: v[order] for n, v in p.items()}
    fig, axes = plt.subplots(2, 3, figsize=(14, 7), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    for j, (name, label) in enumerate([("rho", r"$\rho$"), ("vx", r"$v_x$"), ("By", r"$B_y$")]):
        exact = p[name + "_exact"]
        axes[0, j].plot(p["x"], exact, "-", color="k", lw=1, label="ODE profile")
        axes[0, j].plot(p["x"], p[name], ".", ms=3, color="C0", label="spmhd")
        axes[0, j].set_ylabel(label)
        dev = (p[name] - exact) / exact
        axes[1, j].plot(p["x"], dev, ".-", ms=2, lw=0.5, color="C3")
        axes[1, j].set_ylabel(f"rel. dev. {label}")
        axes[1, j].set_xlabel("x")
        axes[1, j].set_title(f"max |dev| = {np.max(np.abs(dev)):.2e}", fontsize=9)
    for ax in axes.flat:
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    t = final_time(args.dir)
    fig.suptitle("standing isothermal C-shock" + (f", t = {t:g}" if t is not None else "") + f": {args.dir}")
    savefig(fig, os.path.join(args.dir, "c_shock.png"))


def damping(args):
    fig, ax = plt.subplots(figsize=(8, 5))
    for i, d in enumerate(args.dirs):
        path = os.path.join(d, "damping.csv")
        g = read_csv(path)
        need(g, ["t", "amplitude", "analytic"], path)
        a0 = g["analytic"][0]
        label = os.path.basename(os.path.normpath(d))
        ax.semilogy(g["t"], g["analytic"] / a0, "-", color=f"C{i}", lw=1.2, label=f"{label}: exact")
        step = max(1, len(g["t"]) // 40)  # about 40 markers per run
        ax.semilogy(g["t"][::step], g["amplitude"][::step] / a0, "o", mfc="none", color=f"C{i}", ms=5,
                    label=f"{label}: spmhd")
    ax.set_xlabel("t")
    ax.set_ylabel("amplitude / initial amplitude")
    ax.set_title(r"Alfven wave damped by non-ideal diffusion: exact $e^{-\eta k^2 t/2}$")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    savefig(fig, os.path.join(args.out, "damping.png"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="problem", required=True)
    st = sub.add_parser("shock-tube", help="profiles against x (and a reference solution)")
    st.add_argument("dir")
    st.add_argument("--reference", help="reference CSV (columns x rho P vx vy vz Bx By Bz)")
    st.add_argument("--gamma", type=float, help="gamma for the reference u = P/((gamma-1) rho) "
                    "(default: from the reference's header)")
    ot = sub.add_parser("orszag-tang", help="density map")
    ot.add_argument("dir")
    cl = sub.add_parser("current-loop", help="emag/emag(0) against t, and a map of |B|")
    cl.add_argument("dir")
    dv = sub.add_parser("divb", help="div B measure and E_mag against t for several runs (one per scheme)")
    dv.add_argument("dirs", nargs="+", help="run directories; each one's name labels its curve")
    dv.add_argument("--out", default=".", help="directory for divb_schemes.png")
    wh = sub.add_parser("whistler", help="Hall-MHD dispersion relation with the measured phase speeds")
    wh.add_argument("dir")
    wh.add_argument("--etah", type=float, help="eta_H of the analytic curves (default: from dispersion.csv)")
    wh.add_argument("--va", type=float, help="Alfven speed of the analytic curves (default: from dispersion.csv)")
    cs = sub.add_parser("c-shock", help="C-shock profile against the ODE solution")
    cs.add_argument("dir")
    dm = sub.add_parser("damping", help="damped Alfven wave amplitude against t for one or more runs")
    dm.add_argument("dirs", nargs="+", help="damped_alfven run directories; each one's name labels its curves")
    dm.add_argument("--out", default=".", help="directory for damping.png")
    args = ap.parse_args()
    for d in (args.dirs if args.problem in ("divb", "damping") else [args.dir]):
        if not os.path.isdir(d):
            ap.error(f"{d} is not a directory")
    try:
        {"shock-tube": shock_tube, "orszag-tang": orszag_tang, "current-loop": current_loop,
         "divb": divb_schemes, "whistler": whistler, "c-shock": c_shock, "damping": damping}[args.problem](args)
    except (OSError, ValueError) as e:
        sys.stderr.write(f"plot.py: {e}\n")
        sys.exit(1)


if __name__ == "__main__":
    main()
