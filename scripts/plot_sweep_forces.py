#!/usr/bin/python3
"""The barrier load of a slope_impact sweep, case by case: the mean over its realisations (line)
and their range (band), total / solid / fluid, from each realisation's forces_smoothed.h5.
    scripts/plot_sweep_forces.py SWEEP_DIR [out.png]      (default SWEEP_DIR/force_time_cases.png)"""
import glob, os, sys

import h5py
import matplotlib
import numpy as np

matplotlib.use('Agg')
import matplotlib.pyplot as plt

d = sys.argv[1]
out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(d, 'force_time_cases.png')
cases = sorted(glob.glob(os.path.join(d, 'case_*')), key=lambda p: int(p.rsplit('_', 1)[1]))
if not cases:
    sys.exit('plot_sweep_forces: no case_N directories in ' + d)
fig, axs = plt.subplots(1, 3, figsize=(14, 4), sharey=True)
for k, cdir in enumerate(cases):
    files = sorted(glob.glob(os.path.join(cdir, 'r*', 'forces_smoothed.h5')))
    if not files:
        continue
    runs = [h5py.File(f, 'r') for f in files]
    t = runs[0]['time'][:]
    col = 'C%d' % k
    for ax, key in zip(axs, ['force_total', 'force_solid', 'force_fluid']):
        F = np.array([np.interp(t, f['time'][:], f[key][:]) for f in runs])
        ax.plot(t, F.mean(0), color=col, label='%s (mean of %d)' % (os.path.basename(cdir).replace('_', ' '), len(runs)))
        ax.fill_between(t, F.min(0), F.max(0), color=col, alpha=0.25)
for ax, name in zip(axs, ['total', 'solid', 'fluid']):
    ax.set_title('barrier load, %s (smoothed)' % name)
    ax.set_xlabel('t [s]')
    ax.grid(alpha=0.3)
axs[0].set_ylabel('F_x [N]')
axs[0].legend()
fig.tight_layout()
fig.savefig(out, dpi=110)
print('plot_sweep_forces: wrote', out)
