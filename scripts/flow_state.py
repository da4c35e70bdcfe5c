#!/usr/bin/env python3
"""The grains' state at a frame time (Fig. 3 of the seed, t = 4 s) for every realisation of a
slope_impact sweep, finished or not, as mean +- standard error per case:
  - mean speed of the grains (volume weighted) [m/s];
  - the share of grain volume moving faster than 0.1 m/s;
  - the grains' specific angular momentum in the x-z plane about their centroid, L/m [m^2/s]
    (a vortex-like pattern, the paper's cases 4-8, turns; a deposit at rest, cases 1-3, does not).

    scripts/flow_state.py DIR [time_s]       (reads DIR/case_N/rK/particles_*.h5)"""
import glob
import math
import os
import sys

import h5py
import numpy as np


def frame_at(run, t):
    best, bt = None, None
    for f in glob.glob(os.path.join(run, "particles_*.h5")):
        with h5py.File(f, "r") as h:
            ft = float(h.attrs.get("time", np.nan)) if "time" in h.attrs else None
        if ft is None:  # frames every frame_interval: index * interval (the scene's 0.5 s)
            ft = 0.5 * int(os.path.basename(f).split("_")[1].split(".")[0])
        if bt is None or abs(ft - t) < abs(bt - t):
            best, bt = f, ft
    return best, bt


def state(f):
    with h5py.File(f, "r") as h:
        x, z, vx, vz, r = (h[n][:] for n in ("x", "z", "vx", "vz", "radius"))
    m = r ** 3
    s = np.hypot(vx, vz)
    xc, zc = np.average(x, weights=m), np.average(z, weights=m)
    L = np.average((x - xc) * vz - (z - zc) * vx, weights=m)
    return np.average(s, weights=m), np.average(s > 0.1, weights=m), L


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    t = float(sys.argv[2]) if len(sys.argv) > 2 else 4.0
    cases = {}
    for run in sorted(glob.glob(os.path.join(d, "case_*", "r*"))):
        if not os.path.exists(os.path.join(run, "summary.csv")):
            continue
        f, ft = frame_at(run, t)
        if f is None:
            continue
        case = int(run.split(os.sep)[-2].split("_")[1])
        cases.setdefault(case, []).append(state(f))
    print(f"| case | n | mean grain speed at {t:g} s [m/s] | moving share | L/m [m^2/s] |")
    print("|---|---|---|---|---|")
    for case in sorted(cases):
        a = np.array(cases[case])
        n = len(a)
        se = a.std(axis=0, ddof=1) / math.sqrt(n) if n > 1 else np.full(3, np.nan)
        m = a.mean(axis=0)
        print(f"| {case} | {n} | {m[0]:.3g} ± {se[0]:.2g} | {m[1]:.3g} ± {se[1]:.2g} | {m[2]:.3g} ± {se[2]:.2g} |")


if __name__ == "__main__":
    main()
