#!/usr/bin/python3
"""Plots of a slope_impact run (docs/slope_impact.md), from its HDF5 outputs.

  plot_slope_impact.py DIR            one case: force_time.png (as the seed's Fig. 4),
                                      side_view.png (Fig. 3, particles at t = 4 s or the last frame),
                                      front_depth.png (front, depth at the gauge, breakage)
  plot_slope_impact.py DIR --sweep    alpha_froude.png (Fig. 5 over Cui et al. 2015) and
                                      mobility.png (front velocity, arrival, peak forces against fines)
"""
import glob
import json
import os
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.patches
from matplotlib.collections import EllipseCollection
import numpy as np


def read(path, names):
    with h5py.File(path, "r", swmr=True) as f:
        return {n: np.asarray(f[n][...]) for n in names if n in f}


def case_plots(d):
    s = json.load(open(os.path.join(d, "summary.json")))
    raw = read(os.path.join(d, "series.h5"), ["time", "force_total", "force_solid", "force_fluid", "front", "front_bulk", "depth_gauge",
                                              "depth_liquid_gauge", "depth_granular_gauge", "broken", "particles"])
    sm = read(os.path.join(d, "forces_smoothed.h5"), ["time", "force_total", "force_solid", "force_fluid"])
    t = sm["time"]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    ax.plot(raw["time"], raw["force_total"] / 1e3, color="0.85", lw=0.6, label="total (raw)")
    ax.plot(t, sm["force_total"] / 1e3, "k-", lw=1.6, label="total")
    ax.plot(t, sm["force_solid"] / 1e3, "-", color="tab:brown", lw=1.2, label="solid")
    ax.plot(t, sm["force_fluid"] / 1e3, "--", color="tab:blue", lw=1.2, label="fluid")
    for key in ("A", "B", "C"):
        tt, ff = s.get("peak_%s_time_s" % key), s.get("peak_%s_force_N" % key)
        if tt is not None and ff is not None:
            ax.annotate(key, (tt, ff / 1e3), textcoords="offset points", xytext=(0, 6), ha="center", fontweight="bold")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("impact force on the barrier [kN]")
    ax.set_title("%s: impact force (moving average %.2g s)" % (s["label"], s["smoothing_s"]))
    ax.legend(loc="upper left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "force_time.png"), dpi=130)
    plt.close(fig)

    fig, axs = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    axs[0].plot(raw["time"], raw["front"], "k-", label="first arrivals")
    if "front_bulk" in raw:
        axs[0].plot(raw["time"], raw["front_bulk"], "-", color="tab:brown", label="bulk (90% of particles behind)")
    axs[0].set_ylabel("front x [m]")
    axs[0].legend(loc="lower right", fontsize=8)
    axs[1].plot(raw["time"], raw["depth_gauge"], "k-", label="mixture")
    axs[1].plot(raw["time"], raw["depth_liquid_gauge"], "--", color="tab:blue", label="liquid")
    axs[1].plot(raw["time"], raw["depth_granular_gauge"], ":", color="tab:brown", label="granular")
    axs[1].set_ylabel("depth at gauge [m]")
    axs[1].legend(loc="upper right", fontsize=8)
    axs[2].plot(raw["time"], raw["broken"], "k-")
    axs[2].set_ylabel("particles broken")
    axs[2].set_xlabel("t [s]")
    for a in axs:
        a.grid(alpha=0.3)
    fig.suptitle("%s: front, flow depth at the gauge, breakage" % s["label"])
    fig.tight_layout()
    fig.savefig(os.path.join(d, "front_depth.png"), dpi=120)
    plt.close(fig)

    frames = sorted(glob.glob(os.path.join(d, "particles_*.h5")))
    if frames:
        best, bt = None, None
        for p in frames:
            with h5py.File(p, "r") as f:
                tf = float(f.attrs["time"]) if "time" in f.attrs else 0.0
            if best is None or abs(tf - 4.0) < abs(bt - 4.0):
                best, bt = p, tf
        P = read(best, ["x", "z", "radius", "type"])
        fig, ax = plt.subplots(figsize=(9, 3.2))
        for typ, col, lab in ((0, "tab:gray", "unbreakable"), (1, "tab:orange", "breakable")):
            m = P["type"] == typ
            if m.any():  # spheres drawn at their true size (data units)
                dia = 2.0 * P["radius"][m]
                ax.add_collection(EllipseCollection(dia, dia, np.zeros_like(dia), units="xy", offsets=np.column_stack([P["x"][m], P["z"][m]]),
                                                    offset_transform=ax.transData, facecolors=col, edgecolors="none", label=lab))
        ax.autoscale_view()
        ax.set_aspect("equal")
        ax.set_xlabel("x along the bed [m]")
        ax.set_ylabel("z normal to the bed [m]")
        ax.set_title("%s: particles at t = %.2f s (side view)" % (s["label"], bt))
        ax.legend(handles=[matplotlib.patches.Patch(color="tab:gray", label="unbreakable"),
                           matplotlib.patches.Patch(color="tab:orange", label="breakable")], loc="upper left", fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(d, "side_view.png"), dpi=130)
        plt.close(fig)


def sweep_plots(d):
    rows = json.load(open(os.path.join(d, "sweep_summary.json")))
    fr = np.array([r["Fr"] or np.nan for r in rows], float)
    al = np.array([r["alpha"] or np.nan for r in rows], float)
    vf = np.array([r["v_fines_table2"] for r in rows], float)
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    good = np.isfinite(fr) & (fr > 0)
    x = np.logspace(-1, 1.3, 100)
    ax.loglog(x, 5.3 * x ** -1.5, "k-", label=r"Cui et al. (2015): $\alpha = 5.3\,Fr^{-1.5}$")
    ax.loglog(fr[good], al[good], "o", mfc="none", mec="tab:red", ms=8, label="this engine (LBM-DEM)")
    for r, f, a in zip(rows, fr, al):
        if np.isfinite(f) and f > 0:
            ax.annotate(str(r["case"]), (f, a), textcoords="offset points", xytext=(5, 3), fontsize=8)
    ax.set_xlabel("Fr")
    ax.set_ylabel(r"$\alpha = P_{max} / (\rho v^2)$")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "alpha_froude.png"), dpi=130)
    plt.close(fig)

    fig, axs = plt.subplots(1, 3, figsize=(12, 3.8))
    v = np.array([r["v_front_m_s"] or np.nan for r in rows], float)
    ta = np.array([r["t_arrival_barrier_s"] or np.nan for r in rows], float)
    ft = np.array([r["F_total_max_N"] for r in rows], float) / 1e3
    fs = np.array([r["F_solid_max_N"] for r in rows], float) / 1e3
    ff = np.array([r["F_fluid_max_N"] for r in rows], float) / 1e3
    axs[0].plot(vf, v, "ko-")
    axs[0].set_ylabel("front velocity at the gauge [m/s]")
    axs[1].plot(vf, ta, "ko-")
    axs[1].set_ylabel("front arrival at the barrier [s]")
    axs[2].plot(vf, ft, "ko-", label="total")
    axs[2].plot(vf, fs, "s-", color="tab:brown", label="solid")
    axs[2].plot(vf, ff, "^--", color="tab:blue", label="fluid")
    axs[2].set_ylabel("peak force (smoothed) [kN]")
    axs[2].legend(fontsize=8)
    for a in axs:
        a.set_xlabel("fines fraction of the case (Table 2)")
        a.grid(alpha=0.3)
    fig.suptitle("mobility and impact against the fines content")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "mobility.png"), dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    if "--sweep" in sys.argv[2:]:
        sweep_plots(sys.argv[1])
    else:
        case_plots(sys.argv[1])
