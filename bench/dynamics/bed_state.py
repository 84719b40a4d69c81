#!/usr/bin/python3
"""State of a bed in a checkpoint (or the last frame of an output): contacts and partners
within the skin per grain, and the spread of the grains' speeds. Of a checkpoint (which holds
the net forces) also the grains that dynamics.dem's freezing could take: deep below the
surface (the highest top of the grains that touch another or the floor, in columns of two
diameters and their neighbours), slower than 1 mm/s, and with a net force below a fraction of
their weight; and how often the contact test changes its outcome along the checkpoint's pair
list, in the list's order.
usage: bed_state.py [--row] FILE.h5 [LX LY [SKIN]]   (x and y periodic with lengths LX, LY;
defaults 2e-3 m, and a skin of a tenth of the smallest radius, as the core's default)
--row prints one line for scripts instead: bulk packing, contacts per grain, median speed,
median net force over the weight, median and largest overlap over the diameter ("-" where the
file has no such value)."""
import sys

import h5py
import numpy as np

args = sys.argv[1:]
one_line = bool(args) and args[0] == "--row"
if one_line:
    args = args[1:]
path = args[0]
lx = float(args[1]) if len(args) > 1 else 2e-3
ly = float(args[2]) if len(args) > 2 else 2e-3
summary = {k: "-" for k in ("phi", "contacts", "speed", "force", "overlap_median", "overlap_max")}


def say(text):
    if not one_line:
        print(text)

with h5py.File(path, "r") as f:
    if "particles" in f:  # checkpoint
        p = f["particles"]
        x = p["position"][()].T
        v = p["velocity"][()].T
        r = p["radius"][()].ravel()
        force = p["force"][()].T
        t = f.attrs["time"]
        ids = p["id"][()].ravel()
        f_pairs = {"pairs": (f["pairs/gid_lo"][()], f["pairs/gid_hi"][()])} if "pairs" in f else {}
    else:  # output: the last frame
        g = f["frames"][sorted(f["frames"].keys())[-1]]
        x = np.stack([g["position_" + c][()] for c in "xyz"], axis=1)
        v = np.stack([g["velocity_" + c][()] for c in "xyz"], axis=1)
        r = g["radius"][()]
        force = None
        t = g.attrs["time"]
        f_pairs = {}
skin = float(args[3]) if len(args) > 3 else 0.1 * r.min()
n = len(r)
contacts = listed = 0
overlaps = []  # of the touching pairs (each twice), over the sum of their radii
touch = x[:, 2] - r <= 0.0  # on the floor
for i0 in range(0, n, 512):  # all pairs, in chunks (minimum image in x and y)
    d = x[i0:i0 + 512, None, :] - x[None, :, :]
    d[..., 0] -= lx * np.round(d[..., 0] / lx)
    d[..., 1] -= ly * np.round(d[..., 1] / ly)
    gap = np.sqrt((d * d).sum(axis=2)) - r[i0:i0 + 512, None] - r[None, :]
    own = np.arange(i0, min(i0 + 512, n))
    gap[own - i0, own] = np.inf
    contacts += int((gap < 0).sum())
    rs = r[i0:i0 + 512, None] + r[None, :]
    overlaps.append((-gap / rs)[gap < 0])
    touch[i0:i0 + 512] |= (gap <= 0).any(axis=1)
    listed += int((gap < skin).sum())
s = np.sqrt((v * v).sum(axis=1))
q = np.quantile(s, [0.5, 0.9, 0.99])
summary["contacts"] = "%.2f" % (contacts / n)
summary["speed"] = "%.2e" % q[0]
say("t = %.4g s, %d grains: %.2f contacts and %.2f partners within the skin (%.3g m) per grain; "
      "speed median %.2e, 90 %% %.2e, 99 %% %.2e, max %.2e m/s"
      % (t, n, contacts / n, listed / n, skin, q[0], q[1], q[2], s.max()))
overlaps = np.concatenate(overlaps)
if len(overlaps):
    q = np.quantile(overlaps, [0.5, 0.99])
    summary["overlap_median"], summary["overlap_max"] = "%.2e" % q[0], "%.2e" % overlaps.max()
    say("overlap of the touching pairs over their diameter: median %.2e, 99 %% %.2e, max %.2e"
          % (q[0], q[1], overlaps.max()))
if force is not None and "pairs" in f_pairs:
    # the checkpoint's pair list in its order: how often its test for contact changes its
    # outcome from one listed pair to the next (the core lists the touching pairs first)
    lo, hi = f_pairs["pairs"]
    row = np.empty(int(ids.max()) + 1, dtype=np.int64)
    row[ids] = np.arange(n)
    i, j = row[lo], row[hi]
    d = x[j] - x[i]
    d[:, 0] -= lx * np.round(d[:, 0] / lx)
    d[:, 1] -= ly * np.round(d[:, 1] / ly)
    in_contact = (d * d).sum(axis=1) < (r[i] + r[j]) ** 2
    p_in = in_contact.mean() if len(in_contact) else 0.0
    say("pair list: %d pairs, %.1f %% in contact; the outcome of the contact test changes %d "
          "times along the list (%.0f if the pairs came in random order)"
          % (len(in_contact), 100 * p_in, np.count_nonzero(in_contact[1:] != in_contact[:-1]),
             2 * p_in * (1 - p_in) * max(len(in_contact) - 1, 0)))
if force is not None:
    d = 2 * r.min()
    nc = max(1, int(lx / (2 * d))), max(1, int(ly / (2 * d)))
    cx = np.minimum((x[:, 0] / lx * nc[0]).astype(int), nc[0] - 1)
    cy = np.minimum((x[:, 1] / ly * nc[1]).astype(int), nc[1] - 1)
    top = np.full(nc, -np.inf)
    np.maximum.at(top, (cx[touch], cy[touch]), x[touch, 2] + r[touch])
    surf = np.full(nc, -np.inf)
    for ox in (-1, 0, 1):
        for oy in (-1, 0, 1):
            surf = np.maximum(surf, np.roll(np.roll(top, ox, 0), oy, 1))
    depth = (surf[cx, cy] - x[:, 2] - r) / d
    ratio = np.sqrt((force * force).sum(axis=1)) / (1030.0 * 4.0 / 3.0 * np.pi * r**3 * 9.81)
    q = np.quantile(ratio, [0.1, 0.5, 0.9])
    summary["force"] = "%.3f" % q[1]
    say("net force / weight (PA12 density): 10 %% %.3f, median %.3f, 90 %% %.3f; %d grains touch "
          "something" % (q[0], q[1], q[2], touch.sum()))
    for depth_d in (3, 5, 8):
        deep = depth > depth_d
        slow = deep & (s < 1e-3)
        say("deeper than %d d: %d grains, %d slower than 1 mm/s; of those with net force below "
              "0.1 / 0.3 / 0.5 / 1 weight: %d / %d / %d / %d" % (
                  depth_d, deep.sum(), slow.sum(), (slow & (ratio < 0.1)).sum(),
                  (slow & (ratio < 0.3)).sum(), (slow & (ratio < 0.5)).sum(),
                  (slow & (ratio < 1.0)).sum()))


def slab_volume(z0, z1):
    """Volume of the grains between the planes z0 < z1 (exact sphere caps)."""
    def below(h):
        a = np.clip(h - (x[:, 2] - r), 0.0, 2.0 * r)
        return np.pi * a * a * (3.0 * r - a) / 3.0
    return float((below(z1) - below(z0)).sum())


d = 2 * r.min()
top_all = np.sort(x[:, 2] + r)
surface = top_all[int(0.99 * n)]  # the surface, below the highest 1 % of tops
bulk = (3 * d, surface - 3 * d)
if bulk[1] > bulk[0]:
    phi = slab_volume(*bulk) / (lx * ly * (bulk[1] - bulk[0]))
    slabs = []
    z = 0.0
    while z + 2 * d <= surface:
        slabs.append(slab_volume(z, z + 2 * d) / (lx * ly * 2 * d))
        z += 2 * d
    summary["phi"] = "%.4f" % phi
    say("packing: surface (99 %% of tops) at %.2f d; bulk (3 d from floor and surface) %.4f; "
          "by 2 d slabs from the floor: %s" % (surface / d, phi, " ".join("%.3f" % p for p in slabs)))
if one_line:
    print(" ".join(summary.values()))
