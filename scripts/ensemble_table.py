#!/usr/bin/env python3
"""A markdown table of a slope_impact sweep, finished or not: for every case, mean +- standard error
over the realisations whose summary.csv exists (DIR/case_N/rK/summary.csv).

    scripts/ensemble_table.py DIR [column ...]"""
import csv
import glob
import math
import os
import sys

DEFAULT = ["t_arrival_barrier_s", "v_front_m_s", "h_gauge_m", "surge_force_N", "fluid_share_at_B", "peak_B_force_N",
           "quasi_static_force_N", "alpha", "alpha_cui_5.3Fr^-1.5", "broken_final", "v_fines_as_table2", "v_fines_table2"]


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    d, cols = sys.argv[1], sys.argv[2:] or DEFAULT
    cases = {}
    for f in sorted(glob.glob(os.path.join(d, "case_*", "r*", "summary.csv"))):
        case = int(f.split(os.sep)[-3].split("_")[1])
        with open(f) as fh:
            cases.setdefault(case, []).append(next(csv.DictReader(fh)))
    print("| case | n | " + " | ".join(cols) + " |")
    print("|---" * (len(cols) + 2) + "|")
    for case in sorted(cases):
        cells = []
        for c in cols:
            v = [float(r[c]) for r in cases[case] if r.get(c, "") not in ("", "nan")]
            if not v:
                cells.append("")
                continue
            m = sum(v) / len(v)
            se = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v)) if len(v) > 1 else float("nan")
            cells.append(f"{m:.4g} ± {se:.2g}" if len(v) > 1 else f"{m:.4g}")
        print(f"| {case} | {len(cases[case])} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
