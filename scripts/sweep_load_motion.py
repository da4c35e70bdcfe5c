#!/usr/bin/env python3
"""What a slope_impact sweep's loads and motion do after the surge, per case as mean +- standard
error over its finished realisations (those with a summary.json):
  - the sign of the fluid load (issue 24, cause 5): the smallest smoothed fluid load from 0.2 s
    after the front's arrival at the barrier to the end (where the 0.1 s average is whole), and the
    raw records below zero after the arrival (series.h5, when present);
  - the load's fluctuation after the surge (the seed's "more fluctuated curve near peak C" of its
    case 6): the standard deviation of the smoothed total, fluid and solid loads over 2.5-6 s;
  - the motion at Fig. 3's time: the kinetic energies of the fluid and of the grains, mean over
    3.9-4.1 s (series.h5, when present).

    scripts/sweep_load_motion.py DIR        (DIR/case_N/rK/{summary.json,forces_smoothed.h5,series.h5})"""
import glob
import json
import os
import sys

import h5py
import numpy as np


def mean_se(values):
    a = np.asarray(values, dtype=float)
    if a.size == 0:
        return "-"
    se = a.std(ddof=1) / np.sqrt(a.size) if a.size > 1 else float("nan")
    return f"{a.mean():.4g} ± {se:.2g}"


def realisations(root, case):
    for s in sorted(glob.glob(os.path.join(root, f"case_{case}", "r*", "summary.json"))):
        yield os.path.dirname(s), json.load(open(s))


def main(root):
    rows = []
    for case in range(1, 9):
        fmin, neg, sd_t, sd_f, sd_s, ke_f, ke_s = [], [], [], [], [], [], []
        for run, s in realisations(root, case):
            with h5py.File(os.path.join(run, "forces_smoothed.h5"), "r") as h:
                t = h["time"][()]
                ff, ft, fs = h["force_fluid"][()], h["force_total"][()], h["force_solid"][()]
            half = 0.5 * s["smoothing_s"]
            ta = s["t_arrival_barrier_s"]
            if ta is not None:
                m = (t > ta + 0.2) & (t >= t[0] + half) & (t <= t[-1] - half)
                if m.any():
                    fmin.append(ff[m].min())
            w = (t >= 2.5) & (t <= 6.0)
            if w.any():
                sd_t.append(ft[w].std()), sd_f.append(ff[w].std()), sd_s.append(fs[w].std())
            series = os.path.join(run, "series.h5")
            if os.path.exists(series):
                with h5py.File(series, "r") as h:
                    ts = h["time"][()]
                    if ta is not None:
                        neg.append(int(np.sum(h["force_fluid"][()][ts > ta] < 0)))
                    k = (ts >= 3.9) & (ts <= 4.1)
                    if k.any():
                        ke_f.append(h["kinetic_energy_fluid"][()][k].mean())
                        ke_s.append(h["kinetic_energy_solid"][()][k].mean())
        if sd_t:
            rows.append((case, len(sd_t), mean_se(fmin), ", ".join(str(n) for n in neg) or "-", mean_se(sd_t), mean_se(sd_f),
                         mean_se(sd_s), mean_se(ke_f), mean_se(ke_s)))
    print("| case | n | smallest smoothed fluid load from arrival + 0.2 s [N] | raw fluid records < 0 after arrival (each realisation) "
          "| sd of F_total over 2.5-6 s [N] | sd of F_fluid [N] | sd of F_solid [N] | fluid kinetic energy at 4 s [J] "
          "| grains' kinetic energy at 4 s [J] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print("| " + " | ".join(str(x) for x in r) + " |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
