#!/usr/bin/python3
"""Plots a dam_break run against Martin & Moyce (1952): front.png (Z vs T) and height.png (H vs tau).
usage: plot_dam_break.py OUT_DIR FRONT_CSV HEIGHT_CSV GATE_DELAY_T FRONT_DATASET HEIGHT_DATASET n
Run with /usr/bin/python3 (Debian matplotlib/numpy), MPLBACKEND=Agg."""
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def read_ref(path, dataset, xc, yc):
    rows = [l for l in open(path) if not l.startswith("#")]
    xs, ys = [], []
    for r in csv.DictReader(rows):
        if r["dataset"] == dataset:
            xs.append(float(r[xc]))
            ys.append(float(r[yc]))
    return xs, ys


def read_sim(path):
    xs, ys = [], []
    with open(path) as f:
        for r in csv.reader(f):
            try:
                xs.append(float(r[0])); ys.append(float(r[1]))
            except ValueError:
                pass
    return xs, ys


def main():
    out, fcsv, hcsv, delay, fds, hds, n = sys.argv[1:8]
    delay, n = float(delay), float(n)
    T, Z = read_sim(os.path.join(out, "front.csv"))
    tau, H = read_sim(os.path.join(out, "height.csv"))
    rT, rZ = read_ref(fcsv, fds, "T", "Z")
    rt, rH = read_ref(hcsv, hds, "tau", "H")
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(rT, rZ, "ko", label=f"Martin & Moyce ({fds})")
    ax.plot(T, Z, "b-", label="LBM free surface")
    ax.plot([t + delay for t in T], Z, "b--", label=f"LBM, + gate delay {delay:g}")
    ax.set_xlabel("T = n t sqrt(g/a)"); ax.set_ylabel("Z = z/a"); ax.set_xlim(0, max(T) + delay)
    ax.legend(); ax.grid(alpha=0.3); fig.tight_layout(); fig.savefig(os.path.join(out, "front.png"), dpi=120)
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(rt, rH, "ko", label=f"Martin & Moyce ({hds})")
    ax.plot(tau, H, "r-", label="LBM free surface")
    ax.plot([t + delay / n for t in tau], H, "r--", label=f"LBM, + gate delay")
    ax.set_xlabel("tau = t sqrt(g/a)"); ax.set_ylabel("H = h/(n^2 a)"); ax.set_xlim(0, max(tau) + delay / n)
    ax.legend(); ax.grid(alpha=0.3); fig.tight_layout(); fig.savefig(os.path.join(out, "height.png"), dpi=120)
    print("plots:", os.path.join(out, "front.png"), os.path.join(out, "height.png"))


if __name__ == "__main__":
    main()
