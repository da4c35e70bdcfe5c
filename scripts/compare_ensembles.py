#!/usr/bin/env python3
"""Compare slope_impact sweeps case by case: mean +- standard error of chosen columns of each
sweep's sweep_realisations.csv, and the difference of the means in standard errors.

    scripts/compare_ensembles.py DIR_A DIR_B [column ...]

A chaotic run is one realisation: compare ensembles, not runs (docs/slope_impact.md)."""
import csv
import math
import sys

DEFAULT = ["t_arrival_gauge_s", "t_arrival_barrier_s", "v_front_m_s", "h_gauge_m", "surge_force_N",
           "peak_B_force_N", "quasi_static_force_N", "broken_final", "v_fines_as_table2"]


def load(d):
    with open(d + "/sweep_realisations.csv") as f:
        rows = list(csv.DictReader(f))
    by = {}
    for r in rows:
        by.setdefault(r["case"], []).append(r)
    return by


def stats(rows, col):
    v = [float(r[col]) for r in rows if r.get(col, "") not in ("", "nan")]
    n = len(v)
    if n == 0:
        return float("nan"), float("nan"), 0
    m = sum(v) / n
    se = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1) / n) if n > 1 else float("nan")
    return m, se, n


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    a, b = load(sys.argv[1]), load(sys.argv[2])
    cols = sys.argv[3:] or DEFAULT
    for case in sorted(set(a) & set(b), key=int):
        print(f"case {case}: A {len(a[case])} realisations, B {len(b[case])}")
        for c in cols:
            ma, sa, _ = stats(a[case], c)
            mb, sb, _ = stats(b[case], c)
            se = math.hypot(sa, sb)
            z = (mb - ma) / se if se > 0 else float("nan")
            print(f"  {c:24s} A {ma:.5g} +- {sa:.2g}   B {mb:.5g} +- {sb:.2g}   B - A {mb - ma:+.4g} ({z:+.1f} SE)")


if __name__ == "__main__":
    main()
