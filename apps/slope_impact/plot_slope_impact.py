#!/usr/bin/python3
"""Plots of a slope_impact run (docs/slope_impact.md), from its HDF5 outputs.

  plot_slope_impact.py DIR            one case: force_time.png (as the seed's Fig. 4),
                                      side_view.png (Fig. 3, particles at t = 4 s or the last frame),
                                      front_depth.png (front, depth at the gauge, breakage)
  plot_slope_impact.py DIR --sweep    alpha_froude.png (Fig. 5 over Cui et al. 2015), mobility.png
                                      (front velocity, bulk front, peak forces against fines), side_views.png
                                      (Fig. 3, t = 4 s) and force_time_cases.png (Fig. 4, cases 2 and 6),
                                      each as the ensemble mean +- standard error (sweep_summary.json)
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
    sm = whole_windows(read(os.path.join(d, "forces_smoothed.h5"), ["time", "force_total", "force_solid", "force_fluid"]),
                       s["smoothing_s"])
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
    ax.legend(loc="lower right")  # the peaks A-C are labelled at the top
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

    frame = frame_near(d, 4.0)
    if frame:
        fig, ax = plt.subplots(figsize=(9, 3.2))
        bt = draw_side_view(ax, frame)
        ax.set_title("%s: particles at t = %.2f s (side view)" % (s["label"], bt))
        ax.legend(handles=[matplotlib.patches.Patch(color="tab:gray", label="unbreakable"),
                           matplotlib.patches.Patch(color="tab:orange", label="breakable")], loc="upper left", fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(d, "side_view.png"), dpi=130)
        plt.close(fig)


def whole_windows(sm, width):
    """The smoothed series where the moving average's window is whole (as the summary's peaks; near the
    ends the window shrinks to the raw samples)."""
    t = sm["time"]
    keep = (t >= t[0] + 0.5 * width - 1e-12) & (t <= t[-1] - 0.5 * width + 1e-12)
    if keep.sum() < 3:
        return sm
    return {k: v[keep] for k, v in sm.items()}


def frame_near(d, t):
    """The particle frame of run directory d nearest to time t, or None."""
    best, bt = None, None
    for p in sorted(glob.glob(os.path.join(d, "particles_*.h5"))):
        with h5py.File(p, "r") as f:
            tf = float(f.attrs["time"]) if "time" in f.attrs else 0.0
        if best is None or abs(tf - t) < abs(bt - t):
            best, bt = p, tf
    return best


def draw_side_view(ax, frame):
    """Spheres of a particle frame at their true size in the x-z plane; returns the frame's time."""
    with h5py.File(frame, "r") as f:
        tf = float(f.attrs["time"]) if "time" in f.attrs else 0.0
    P = read(frame, ["x", "z", "radius", "type"])
    for typ, col in ((0, "tab:gray"), (1, "tab:orange")):
        m = P["type"] == typ
        if m.any():
            dia = 2.0 * P["radius"][m]
            ax.add_collection(EllipseCollection(dia, dia, np.zeros_like(dia), units="xy", offsets=np.column_stack([P["x"][m], P["z"][m]]),
                                                offset_transform=ax.transData, facecolors=col, edgecolors="none"))
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x along the bed [m]")
    ax.set_ylabel("z normal to the bed [m]")
    return tf


def realisation_dirs(d, case):
    """The run directories of a case of sweep d: d/case_N/rK (an ensemble) or d/case_N."""
    dirs = sorted(glob.glob(os.path.join(d, "case_%d" % case, "r*")), key=lambda p: int(os.path.basename(p)[1:]) if os.path.basename(p)[1:].isdigit() else 0)
    dirs = [p for p in dirs if os.path.isfile(os.path.join(p, "summary.json"))]
    return dirs or [os.path.join(d, "case_%d" % case)]


def sweep_plots(d):
    """Fig. 3, 4 and 5 of the seed and the mobility figure, from the ensemble summary (mean +- SE)."""
    rows = json.load(open(os.path.join(d, "sweep_summary.json")))

    def col(name):
        return np.array([np.nan if r.get(name) is None else r[name] for r in rows], float)

    def err(name):
        return np.nan_to_num(col(name + "_se"))

    n = [r["realisations"] for r in rows]
    what = "mean $\\pm$ SE of %s realisations" % (str(min(n)) if min(n) == max(n) else "%d-%d" % (min(n), max(n)))
    fr, al = col("Fr"), col("alpha")
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    good = np.isfinite(fr) & (fr > 0) & np.isfinite(al) & (al > 0)
    x = np.logspace(-1, 1.3, 100)
    ax.loglog(x, 5.3 * x ** -1.5, "k-", label=r"Cui et al. (2015): $\alpha = 5.3\,Fr^{-1.5}$")
    ax.errorbar(fr[good], al[good], xerr=err("Fr")[good], yerr=err("alpha")[good], fmt="o", mfc="none", mec="tab:red",
                ecolor="tab:red", ms=8, capsize=3, label="this engine (LBM-DEM), " + what)
    for r, f, a, g in zip(rows, fr, al, good):
        if g:
            ax.annotate(str(r["case"]), (f, a), textcoords="offset points", xytext=(5, 3), fontsize=8)
    ax.set_xlabel("Fr")
    ax.set_ylabel(r"$\alpha = P_{max} / (\rho v^2)$")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "alpha_froude.png"), dpi=130)
    plt.close(fig)

    vf = col("v_fines_table2")
    fig, axs = plt.subplots(1, 3, figsize=(12, 3.8))
    axs[0].errorbar(vf, col("v_front_m_s"), yerr=err("v_front_m_s"), fmt="ko-", capsize=3)
    axs[0].set_ylabel("front velocity at the gauge [m/s]")
    if "front_bulk_final_m" in rows[0]:  # the barrier stops the first arrivals: the bulk's front measures mobility
        axs[1].errorbar(vf, col("front_bulk_final_m"), yerr=err("front_bulk_final_m"), fmt="ko-", capsize=3)
        axs[1].set_ylabel("bulk front at the end (90% of grains behind) [m]")
    else:
        axs[1].errorbar(vf, col("front_max_m"), yerr=err("front_max_m"), fmt="ko-", capsize=3)
        axs[1].set_ylabel("runout: farthest front [m]")
    for name, fmt, c, lab in (("F_total_max_N", "o-", "k", "total"), ("F_solid_max_N", "s-", "tab:brown", "solid"),
                              ("F_fluid_max_N", "^--", "tab:blue", "fluid")):
        axs[2].errorbar(vf, col(name) / 1e3, yerr=err(name) / 1e3, fmt=fmt, color=c, capsize=3, label=lab)
    axs[2].set_ylabel("peak force (smoothed) [kN]")
    axs[2].legend(fontsize=8)
    for a in axs:
        a.set_xlabel("fines fraction of the case (Table 2)")
        a.grid(alpha=0.3)
    fig.suptitle("mobility and impact against the fines content (%s)" % what)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "mobility.png"), dpi=120)
    plt.close(fig)

    # Fig. 3: the side views at t = 4 s, one per case (its first realisation)
    views = [(r["case"], frame_near(realisation_dirs(d, r["case"])[0], 4.0)) for r in rows]
    views = [(c, f) for c, f in views if f]
    if views:
        ncol = 2 if len(views) > 1 else 1
        nrow = (len(views) + ncol - 1) // ncol
        fig, axs = plt.subplots(nrow, ncol, figsize=(6.5 * ncol, 3.6 * nrow), squeeze=False)
        for a, (c, f) in zip(axs.flat, views):
            tf = draw_side_view(a, f)
            a.set_title("case %d, t = %.2f s" % (c, tf), fontsize=9)
        # one extent for every case, so that the deposits compare at a glance
        used = list(axs.flat)[:len(views)]
        x0 = min(a.dataLim.x0 for a in used); x1 = max(a.dataLim.x1 for a in used)
        z1 = max(a.dataLim.y1 for a in used)
        for a in used:
            a.set_xlim(x0 - 0.02, x1 + 0.02)
            a.set_ylim(0.0, z1 + 0.02)
        for a in list(axs.flat)[len(views):]:
            a.axis("off")
        fig.suptitle("side views (seed Fig. 3): unbreakable grey, breakable orange")
        fig.tight_layout()
        fig.savefig(os.path.join(d, "side_views.png"), dpi=110)
        plt.close(fig)

    # Fig. 4: cases 2 and 6, solid, fluid and total, ensemble mean with a band of +- SE
    cases = [c for c in (2, 6) if any(r["case"] == c for r in rows)] or [rows[0]["case"]]
    fig, axs = plt.subplots(1, len(cases), figsize=(6.5 * len(cases), 4), squeeze=False)
    for a, c in zip(axs.flat, cases):
        width = rows[0].get("smoothing_s") or 0.0
        runs = [whole_windows(read(os.path.join(p, "forces_smoothed.h5"), ["time", "force_total", "force_solid", "force_fluid"]), width)
                for p in realisation_dirs(d, c) if os.path.isfile(os.path.join(p, "forces_smoothed.h5"))]
        if not runs:
            continue
        m = min(len(r["time"]) for r in runs)
        t = runs[0]["time"][:m]
        for name, c2, ls, lab in (("force_total", "k", "-", "total"), ("force_solid", "tab:brown", "-", "solid"),
                                  ("force_fluid", "tab:blue", "--", "fluid")):
            y = np.array([r[name][:m] for r in runs]) / 1e3
            mean = y.mean(axis=0)
            a.plot(t, mean, ls, color=c2, lw=1.4, label=lab)
            if len(runs) > 1:
                se = y.std(axis=0, ddof=1) / np.sqrt(len(runs))
                a.fill_between(t, mean - se, mean + se, color=c2, alpha=0.2, lw=0)
        a.set_title("case %d (%d realisation%s)" % (c, len(runs), "s" if len(runs) > 1 else ""))
        a.set_xlabel("t [s]")
        a.set_ylabel("impact force on the barrier [kN]")
        a.grid(alpha=0.3)
        a.legend(loc="upper left", fontsize=8)
    fig.suptitle("impact force (seed Fig. 4): ensemble mean, band $\\pm$ SE")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "force_time_cases.png"), dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    if "--sweep" in sys.argv[2:]:
        sweep_plots(sys.argv[1])
    else:
        case_plots(sys.argv[1])
