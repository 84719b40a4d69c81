#!/usr/bin/python3
"""State of a bed in a checkpoint (or the last frame of an output): contacts and partners
within the skin per grain, and the spread of the grains' speeds.
usage: bed_state.py FILE.h5 [LX LY [SKIN]]   (x and y periodic with lengths LX, LY; defaults
2e-3 m, and a skin of a tenth of the smallest radius, as the core's default)"""
import sys

import h5py
import numpy as np

path = sys.argv[1]
lx = float(sys.argv[2]) if len(sys.argv) > 2 else 2e-3
ly = float(sys.argv[3]) if len(sys.argv) > 3 else 2e-3
with h5py.File(path, "r") as f:
    if "particles" in f:  # checkpoint
        p = f["particles"]
        x = p["position"][()].T
        v = p["velocity"][()].T
        r = p["radius"][()].ravel()
        t = f.attrs["time"]
    else:  # output: the last frame
        g = f["frames"][sorted(f["frames"].keys())[-1]]
        x = np.stack([g["position_" + c][()] for c in "xyz"], axis=1)
        v = np.stack([g["velocity_" + c][()] for c in "xyz"], axis=1)
        r = g["radius"][()]
        t = g.attrs["time"]
skin = float(sys.argv[4]) if len(sys.argv) > 4 else 0.1 * r.min()
n = len(r)
contacts = listed = 0
for i0 in range(0, n, 512):  # all pairs, in chunks (minimum image in x and y)
    d = x[i0:i0 + 512, None, :] - x[None, :, :]
    d[..., 0] -= lx * np.round(d[..., 0] / lx)
    d[..., 1] -= ly * np.round(d[..., 1] / ly)
    gap = np.sqrt((d * d).sum(axis=2)) - r[i0:i0 + 512, None] - r[None, :]
    own = np.arange(i0, min(i0 + 512, n))
    gap[own - i0, own] = np.inf
    contacts += int((gap < 0).sum())
    listed += int((gap < skin).sum())
s = np.sqrt((v * v).sum(axis=1))
q = np.quantile(s, [0.5, 0.9, 0.99])
print("t = %.4g s, %d grains: %.2f contacts and %.2f partners within the skin (%.3g m) per grain; "
      "speed median %.2e, 90 %% %.2e, 99 %% %.2e, max %.2e m/s"
      % (t, n, contacts / n, listed / n, skin, q[0], q[1], q[2], s.max()))
