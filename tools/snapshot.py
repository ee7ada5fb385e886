# SPDX-License-Identifier: MIT
"""Read spmhd's HDF5 snapshots (SWIFT/GADGET layout) and CSV outputs with numpy and h5py.

    from snapshot import load
    s = load("out/sod1d/snapshot_0002.hdf5")   # or a final.csv
    s.time, s.dim, s["Density"], s.pos         # positions un-shifted (Coordinates + Header/BoxLo), N x dim

Fields keep the snapshot's names (Density, InternalEnergy, Pressures, MagneticField, MagneticDivergences, ...);
a final.csv is mapped onto the same names so that every tool takes either.
"""
import os

import numpy as np

CSV_NAMES = {"rho": "Density", "u": "InternalEnergy", "P": "Pressures", "h": "SmoothingLength", "m": "Masses",
             "alpha": "ViscosityParameters", "divv": "VelocityDivergences", "divB": "MagneticDivergences",
             "alphaB": "ResistivityParameters"}


class Snapshot:
    def __init__(self, path, time, dim, fields, box_lo, box_size, parameters, periodic=(0, 0, 0)):
        self.path, self.time, self.dim, self.periodic = path, time, dim, tuple(periodic)
        self.fields, self.box_lo, self.box_size, self.parameters = fields, box_lo, box_size, parameters
        self.pos = fields["Coordinates"][:, :dim] + box_lo[:dim]

    def __getitem__(self, name):
        if name not in self.fields:
            raise KeyError(f"{self.path} has no field '{name}' (has: {', '.join(sorted(self.fields))})")
        return self.fields[name]

    def __contains__(self, name):
        return name in self.fields

    def free(self):
        """Mask of the free (non-boundary) particles."""
        flags = self.fields.get("BoundaryFlags")
        return np.ones(len(self.pos), bool) if flags is None else flags == 0


def load(path):
    """A Snapshot from an .hdf5 snapshot/checkpoint or from a driver's final.csv."""
    if path.endswith(".csv"):
        return _load_csv(path)
    import h5py  # Debian: python3-h5py
    with h5py.File(path, "r") as f:
        h = f["Header"].attrs
        dim = int(h["Dimension"][0])
        fields = {k: v[()] for k, v in f["PartType0"].items()}
        params = {k: (v.decode() if isinstance(v, bytes) else str(v)) for k, v in f["Parameters"].attrs.items()}
        lo = np.asarray(h["BoxLo"], float) if "BoxLo" in h else np.zeros(3)
        periodic = tuple(int(p) for p in h["Periodic"]) if "Periodic" in h else (0, 0, 0)
        return Snapshot(path, float(h["Time"][0]), dim, fields, lo, np.asarray(h["BoxSize"], float), params, periodic)


def _load_csv(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    names = data.dtype.names
    dim = sum(a in names for a in "xyz")
    n = len(data)
    coords = np.zeros((n, 3))
    for k, a in enumerate("xyz"[:dim]):
        coords[:, k] = data[a]
    fields = {"Coordinates": coords}
    vel = [c for c in ("vx", "vy", "vz") if c in names]
    fields["Velocities"] = np.column_stack([data[c] for c in vel])
    if "Bx" in names:
        fields["MagneticField"] = np.column_stack([data[c] for c in ("Bx", "By", "Bz") if c in names])
    for c in names:
        fields[CSV_NAMES.get(c, c)] = data[c]
    time = np.nan
    g = os.path.join(os.path.dirname(path), "globals.csv")
    if os.path.exists(g):
        time = float(np.genfromtxt(g, delimiter=",", names=True)["t"][-1])
    lo, size = np.zeros(3), np.ones(3)
    return Snapshot(path, time, dim, fields, lo, size, {})
