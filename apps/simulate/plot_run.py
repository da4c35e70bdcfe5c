#!/usr/bin/python3
"""Plots a `simulate` run from its HDF5 outputs: series.png (energy, mean velocity, wall forces over
time) and, when profile.h5 exists, profile.png (u_x(z)). For a periodic inclined channel between
two plates the laminar solution u(z) = g sin(theta) z (H - z) / (2 nu) is drawn over it."""
import math
import os
import sys
import tomllib

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def attr(obj, key):
    v = obj.attrs.get(key, "")
    return v.decode() if isinstance(v, bytes) else str(v)


def plot_particles(out, f):
    """Granular runs: barrier load and front over time; side view of the last particle frame."""
    t = f["time"][:]
    fig, ax = plt.subplots(1, 2, figsize=(11, 3.8))
    if "solid_force_barrier_x" in f:
        ax[0].plot(t, f["solid_force_barrier_x"][:], label="solid (contacts)")
        if "force_barrier_x" in f:
            ax[0].plot(t, f["force_barrier_x"][:], label="fluid")
        ax[0].set(xlabel="t [s]", ylabel="force on barrier, normal [N]")
        ax[0].legend()
    ax[1].plot(t, f["front_x"][:])
    ax[1].set(xlabel="t [s]", ylabel="granular front x [m]")
    fig.suptitle(attr(f, "scene"))
    fig.tight_layout()
    fig.savefig(os.path.join(out, "barrier_force.png"), dpi=120)
    frames = sorted(p for p in os.listdir(out) if p.startswith("particles_") and p.endswith(".h5"))
    if not frames:
        return
    with h5py.File(os.path.join(out, frames[-1]), "r") as g:
        x, z, r, ty = g["x"][:], g["z"][:], g["radius"][:], g["type"][:]
        tf = float(attr(g, "time"))
    fig, ax = plt.subplots(figsize=(11, 3.2))
    for k, (name, col) in enumerate((("unbreakable", "tab:gray"), ("breakable", "tab:orange"))):
        m = ty == k
        ax.scatter(x[m], z[m], s=(r[m] / r.max() * 3) ** 2, c=col, label=name, linewidths=0)
    ax.set(xlabel="x along the bed [m]", ylabel="z normal to the bed [m]", aspect="equal", title=f"side view, t = {tf:.2f} s")
    ax.legend(loc="upper right")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "side_view.png"), dpi=120)


def main(out):
    with h5py.File(os.path.join(out, "series.h5"), "r") as f:
        if "front_x" in f:
            plot_particles(out, f)
        if "kinetic_energy" not in f or f["kinetic_energy"][:].max() == 0:
            return
        t = f["time"][:]
        fig, ax = plt.subplots(1, 3, figsize=(13, 3.6))
        ax[0].plot(t, f["kinetic_energy"][:])
        ax[0].set(xlabel="t [s]", ylabel="kinetic energy [J]")
        ax[1].plot(t, f["mean_velocity_x"][:], label="mean $u_x$")
        ax[1].plot(t, f["max_speed"][:], label="max |u|")
        ax[1].set(xlabel="t [s]", ylabel="velocity [m/s]")
        ax[1].legend()
        for name in ("bed", "lid", "barrier"):
            key = f"force_{name}_x"
            if key in f:
                ax[2].plot(t, f[key][:], label=f"{name}, x")
        ax[2].set(xlabel="t [s]", ylabel="fluid force on wall [N]")
        ax[2].legend()
        fig.suptitle(attr(f, "scene"))
        fig.tight_layout()
        fig.savefig(os.path.join(out, "series.png"), dpi=120)
    prof = os.path.join(out, "profile.h5")
    if not os.path.exists(prof):
        return
    with h5py.File(prof, "r") as f:
        z, u = f["z"][:], f["u_x"][:]
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(u, z, "o", ms=3, label="LBM")
    with open(os.path.join(out, "scene.toml"), "rb") as fh:
        sc = tomllib.load(fh)
    dom, fl = sc["domain"], sc.get("fluid", {})
    per = dom.get("periodic", {})
    if per.get("x") and per.get("y") and not per.get("z") and dom.get("slope_deg", 0) != 0:
        H = dom["size"][2]
        nu = fl["viscosity"] / fl.get("density", 1000.0)
        gs = dom.get("gravity", 9.81) * math.sin(math.radians(dom["slope_deg"]))
        zz = [H * k / 200 for k in range(201)]
        ua = [gs * zi * (H - zi) / (2 * nu) for zi in zz]
        ax.plot(ua, zz, "-", label="laminar solution")
        exact = [gs * zi * (H - zi) / (2 * nu) for zi in z]
        l2 = math.sqrt(sum((a - b) ** 2 for a, b in zip(u, exact)) / sum(b * b for b in exact))
        ax.set_title(f"L2 error {l2:.2e}")
        print(f"plot_run: profile L2 error against the laminar solution: {l2:.3e}")
    ax.set(xlabel="$u_x$ [m/s]", ylabel="z [m]")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "profile.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
