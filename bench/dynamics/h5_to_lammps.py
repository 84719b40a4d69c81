#!/usr/bin/python3
"""Writes frame 0 of an slsdem output (positions, radii) as a LAMMPS data file
for atom_style sphere, so that LAMMPS starts from the very same grains.
usage: h5_to_lammps.py RUN.h5 OUT.data XLO XHI YLO YHI ZLO ZHI DENSITY"""
import sys

import h5py

src, out = sys.argv[1], sys.argv[2]
lo_hi = [float(v) for v in sys.argv[3:9]]
density = float(sys.argv[9])
with h5py.File(src, "r") as f:
    frame = f["frames"][sorted(f["frames"].keys())[0]]
    x, y, z = (frame["position_" + c][()] for c in "xyz")
    r = frame["radius"][()]
with open(out + ".partial", "w") as o:
    o.write("grains from %s, frame 0\n\n%d atoms\n1 atom types\n\n" % (src, len(r)))
    for k, axis in enumerate("xyz"):
        o.write("%.9g %.9g %slo %shi\n" % (lo_hi[2 * k], lo_hi[2 * k + 1], axis, axis))
    o.write("\nAtoms # sphere\n\n")
    for i in range(len(r)):
        o.write("%d 1 %.12g %.9g %.12g %.12g %.12g\n" % (i + 1, 2 * r[i], density, x[i], y[i], z[i]))
import os

os.replace(out + ".partial", out)
