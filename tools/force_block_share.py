#!/usr/bin/env python3
"""The share of touching (and listed) pairs whose partner lies in a later block of the force pass
(Simulation::compute_forces, force_block_grains), on saved packings, in the order the engine keeps
the grains: serpentine rows of list-sized cells (Simulation::sort_grains). Those pairs go through
their slots; the others are added straight into both grains (docs/performance.md "Forces without
slots").

    build/grainflow bench --N 10000 --steps 10 --repeats 1 --warm-strain 0 --prepared-out p1e4.json
    /usr/bin/python3 tools/force_block_share.py p1e4.json [more packings ...]

A packing at rest has no Lees-Edwards shift, so the minimum image is the plain periodic one.
"""
import json
import math
import sys

import numpy as np
from scipy.spatial import cKDTree

SKIN = 0.2  # the skin of the paper grid's records at I <= 0.1 [d]
GRAIN_CHUNK = 512  # kGrainChunk (core/parallel.hpp)


def force_block_grains(n):
    """as in sim/simulation.cpp: about 8 sqrt(N) grains, whole chunks of 512"""
    return GRAIN_CHUNK * max(1, math.ceil(8.0 * math.sqrt(n) / GRAIN_CHUNK))


def share(path):
    d = json.load(open(path))
    g, lx, ly = d["grains"], d["box"]["lx"], d["box"]["ly"]
    x, y, r = np.array(g["x"]) % lx, np.array(g["y"]) % ly, np.array(g["radius"])
    n = len(x)
    reach = 2.0 * r.max() + SKIN
    nx, ny = max(1, int(lx / reach)), max(1, int(ly / reach))
    cx = np.minimum(nx - 1, (x / lx * nx).astype(int))
    cy = np.minimum(ny - 1, (y / ly * ny).astype(int))
    key = cy * nx + np.where(cy % 2 == 0, cx, nx - 1 - cx)  # serpentine rows
    order = np.argsort(key, kind="stable")
    x, y, r = x[order], y[order], r[order]
    pairs = cKDTree(np.c_[x, y], boxsize=[lx, ly]).query_pairs(reach, output_type="ndarray")
    i, j = pairs.min(1), pairs.max(1)  # the half list's owner i < partner j
    dx = x[j] - x[i]
    dx -= lx * np.round(dx / lx)
    dy = y[j] - y[i]
    dy -= ly * np.round(dy / ly)
    dist = np.hypot(dx, dy)
    listed, touching = dist < r[i] + r[j] + SKIN, dist < r[i] + r[j]
    blocks = force_block_grains(n)
    later = (j // blocks) > (i // blocks)
    return n, blocks, listed.sum() / n, touching.sum() / n, later[listed].mean(), later[touching].mean()


if __name__ == "__main__":
    print("| packing | N | block [grains] | listed a grain | touching a grain | listed into a later block | touching into a later block |")
    print("|---|---|---|---|---|---|---|")
    for p in sys.argv[1:]:
        n, b, la, ta, ll, tl = share(p)
        print(f"| {p} | {n} | {b} | {la:.2f} | {ta:.2f} | {100 * ll:.1f}% | {100 * tl:.1f}% |")
