#!/usr/bin/python3
"""Writes the grains of an slsdem checkpoint (positions, radii, velocities and
spins) as a LAMMPS data file for atom_style sphere, so that LAMMPS continues
from the very same bed. Contact history is not carried over: LAMMPS starts its
tangential springs at zero.
usage: checkpoint_to_lammps.py CHECKPOINT.h5 OUT.data XLO XHI YLO YHI ZLO ZHI DENSITY"""
import os
import sys

import h5py

src, out = sys.argv[1], sys.argv[2]
lo_hi = [float(v) for v in sys.argv[3:9]]
density = float(sys.argv[9])
with h5py.File(src, "r") as f:
    if f.attrs.get("format") != b"slsdem-checkpoint" and f.attrs.get("format") != "slsdem-checkpoint":
        sys.exit("%s: not an slsdem checkpoint (attribute format)" % src)
    p = f["particles"]
    x = p["position"][()]
    v = p["velocity"][()]
    w = p["angular_velocity"][()]
    r = p["radius"][()][0]
n = len(r)
with open(out + ".partial", "w") as o:
    o.write("grains of %s\n\n%d atoms\n1 atom types\n\n" % (os.path.basename(src), n))
    for k, axis in enumerate("xyz"):
        o.write("%.9g %.9g %slo %shi\n" % (lo_hi[2 * k], lo_hi[2 * k + 1], axis, axis))
    o.write("\nAtoms # sphere\n\n")
    for i in range(n):
        o.write("%d 1 %.17g %.9g %.17g %.17g %.17g\n" % (i + 1, 2 * r[i], density, x[0][i], x[1][i], x[2][i]))
    o.write("\nVelocities\n\n")
    for i in range(n):
        o.write("%d %.17g %.17g %.17g %.17g %.17g %.17g\n" % (i + 1, v[0][i], v[1][i], v[2][i], w[0][i], w[1][i], w[2][i]))
os.replace(out + ".partial", out)
