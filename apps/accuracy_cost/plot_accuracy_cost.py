#!/usr/bin/python3
"""Error against wall time (log-log), one labelled point per setting, from an accuracy_cost table.

plot_accuracy_cost.py --csv DIR/NAME.csv --png DIR/NAME.png --errors col1,col2 --label L1 --label L2 --title T
Rows whose error is empty (the reference run of a self-convergence measure) are drawn on the
bottom axis with a downward triangle. Run with MPLBACKEND=Agg through /usr/bin/python3.
"""
import argparse
import csv
import math

import matplotlib.pyplot as plt
from matplotlib.ticker import FuncFormatter, NullFormatter


def number(text):
    try:
        v = float(text)
    except ValueError:
        return math.nan
    return v


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--csv", required=True)
    ap.add_argument("--png", required=True)
    ap.add_argument("--errors", required=True, help="comma-separated error columns")
    ap.add_argument("--label", action="append", default=[], help="legend label of each error column, in order")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    with open(a.csv, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = a.errors.split(",")
    labels = a.label + cols[len(a.label):]
    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    positive = [number(r[c]) for r in rows for c in cols if c in r and number(r[c]) > 0]
    floor = min(positive) / 3 if positive else 1e-3
    markers = ["o", "s", "D", "^"]
    for k, c in enumerate(cols):
        if c not in rows[0]:
            continue
        groups = sorted({r["group"] for r in rows}, key=[r["group"] for r in rows].index)
        for g_i, g in enumerate(groups):
            sel = [r for r in rows if r["group"] == g and number(r[c]) > 0]
            if not sel:
                continue
            t = [number(r["wall_s"]) for r in sel]
            e = [number(r[c]) for r in sel]
            name = labels[k] if len(groups) == 1 else f"{labels[k]}: {g}"
            ax.plot(t, e, marker=markers[g_i % len(markers)], ls="-" if k == 0 else "--", color=f"C{k}",
                    mfc="white" if g_i else f"C{k}", label=name)
            for r, ti, ei in zip(sel, t, e):
                ax.annotate(r["setting"], (ti, ei), textcoords="offset points", xytext=(4, 4), fontsize=7, color=f"C{k}")
    refs = {r["setting"]: number(r["wall_s"]) for r in rows if any(c in r and r[c] == "" for c in cols)}
    for s, t in refs.items():
        ax.plot([t], [floor], marker="v", color="k", ls="none")
        ax.annotate(s + " (reference)", (t, floor), textcoords="offset points", xytext=(4, 4), fontsize=7)
    ax.set_xscale("log")
    ax.set_yscale("log")
    plain = FuncFormatter(lambda v, _: f"{v:g}")
    times = [number(r["wall_s"]) for r in rows if number(r["wall_s"]) > 0]
    ax.xaxis.set_major_formatter(plain)  # a narrow time range gets labelled minor ticks too
    ax.xaxis.set_minor_formatter(plain if times and max(times) / min(times) < 20 else NullFormatter())
    threads = sorted({r["threads"] for r in rows})
    ax.set_xlabel("wall time [s] (%s thread(s) on %s shared cores)" % ("/".join(threads), rows[0]["cores"]))
    ax.set_ylabel("error")
    ax.set_title(a.title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.png, dpi=120)


if __name__ == "__main__":
    main()
