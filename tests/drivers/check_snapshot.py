#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""check_snapshot.py SNAPSHOT FINAL_CSV UNIT_MASS UNIT_LENGTH UNIT_TIME

Opens a driver's snapshot with h5py and with yt (its `swift` frontend) and checks them against the same run's
final.csv: the SWIFT layout (Header with 6-entry NumPart arrays, Units, Code, unit attributes and the Fletcher-32
filter on every dataset), positions, densities and B at 1e-13 relative (final.csv has 17 digits; Coordinates are shifted by BoxLo), and that yt
converts code units to cgs with the run's --unit-mass/--unit-length/--unit-time.  Exit status 1 on any mismatch.
"""
import sys

import h5py
import numpy as np
import yt


def fail(msg):
    print("check_snapshot.py: FAIL: " + msg)
    sys.exit(1)


def close(name, got, want, rtol=1e-13):
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    if got.shape != want.shape:
        fail(f"{name}: shape {got.shape}, expected {want.shape}")
    scale = max(np.abs(want).max(), 1e-300)
    err = np.abs(got - want).max() / scale
    if not err < rtol:
        fail(f"{name}: max relative difference {err:.3e} > {rtol:g}")
    print(f"  {name}: {got.shape[0]} values agree to {err:.1e}")


def main():
    snap, csv, um, ul, ut = sys.argv[1], sys.argv[2], *map(float, sys.argv[3:6])
    table = np.genfromtxt(csv, delimiter=",", names=True)

    with h5py.File(snap, "r") as f:
        h = f["Header"].attrs
        for key in ("NumPart_ThisFile", "NumPart_Total", "MassTable"):
            if len(h[key]) != 6:
                fail(f"Header/{key} has {len(h[key])} entries, not 6")
        if h["Code"] != b"SWIFT" or f["Code"].attrs["Code"] != b"spmhd":
            fail("Header/Code must be SWIFT (the layout) and /Code/Code spmhd")
        for group in ("Units", "Parameters", "Code", "PartType0", "RuntimePars", "Policy", "HydroScheme"):
            if group not in f:
                fail(f"no /{group}")
        if not np.isclose(f["Units"].attrs["Unit length in cgs (U_L)"][0], ul, rtol=1e-15):
            fail("Units/U_L is not the run's --unit-length")
        n = int(h["NumPart_ThisFile"][0])
        lo = h["BoxLo"]
        for name, d in f["PartType0"].items():
            if d.shape[0] != n:
                fail(f"PartType0/{name} has {d.shape[0]} rows, NumPart_ThisFile[0] = {n}")
            if not d.fletcher32:
                fail(f"PartType0/{name} has no Fletcher-32 filter")
            for a in ("U_M exponent", "U_L exponent", "U_t exponent", "Description",
                      "Conversion factor to CGS (not including cosmological corrections)"):
                if a not in d.attrs:
                    fail(f"PartType0/{name} lacks the attribute '{a}'")
        free = f["PartType0/BoundaryFlags"][:] == 0
        x_h5 = f["PartType0/Coordinates"][:][free] + lo
        close("h5py Coordinates vs final.csv", x_h5[:, 0], table["x"])
        close("h5py Density vs final.csv", f["PartType0/Density"][:][free], table["rho"])
        has_b = "MagneticField" in f["PartType0"]
        dim = int(h["Dimension"][0])
        print(f"h5py: {snap}: {n} particles, {dim}D, layout and attributes as expected")

    # the XDMF companion: well-formed, and every DataItem names a dataset of the snapshot with its shape
    import xml.etree.ElementTree as ET
    xmf = snap[: -len(".hdf5")] + ".xmf"
    items = ET.parse(xmf).getroot().iter("DataItem")
    with h5py.File(snap, "r") as f:
        count = 0
        for item in items:
            file, path = item.text.strip().split(":")
            dims = tuple(int(d) for d in item.attrib["Dimensions"].split())
            if file != snap.split("/")[-1] or path not in f or f[path].shape != dims:
                fail(f"{xmf}: DataItem {item.text} {dims} does not match the snapshot")
            count += 1
        if count != len(f["PartType0"]):
            fail(f"{xmf}: {count} DataItems for {len(f['PartType0'])} datasets")
    print(f"xdmf: {xmf}: {count} DataItems, each a dataset of the snapshot with its shape")

    yt.set_log_level(40)
    ds = yt.load(snap)
    if type(ds).__name__ != "SwiftDataset":
        fail(f"yt chose {type(ds).__name__}, not the swift frontend")
    ad = ds.all_data()
    order = np.argsort(ad["PartType0", "ParticleIDs"].d)
    flags = ad["PartType0", "BoundaryFlags"].d[order] == 0
    x = ad["PartType0", "Coordinates"].d[order][flags]
    axes = "xyz"[:dim]
    for k, axis in enumerate(axes):
        close(f"yt Coordinates[{axis}] vs final.csv", x[:, k] + lo[k], table[axis])
    rho = ad["PartType0", "Density"][order][flags]
    close("yt Density vs final.csv", rho.d, table["rho"])
    close("yt density in g/cm^3", rho.in_cgs().d, table["rho"] * um / ul**3)
    if not np.isclose(float(ds.time_unit.in_cgs()), ut, rtol=1e-12):
        fail(f"yt time unit {ds.time_unit} is not {ut} s")
    if has_b:
        B = ad["PartType0", "MagneticField"].d[order][flags]
        for k, axis in enumerate("xyz"[: B.shape[1]]):
            col = "B" + axis
            if col in table.dtype.names:
                close(f"yt MagneticField[{axis}] vs final.csv", B[:, k], table[col])
    print(f"yt {yt.__version__}: {snap} loaded by the swift frontend; values as written")


if __name__ == "__main__":
    main()
