#!/usr/bin/python3
"""Mesh health of a suspension against time: over all cells at each output row, the smallest
control-triangle angle, the largest curvature, the largest tension and the largest volume change,
several runs overlaid (docs/suspension.md, "Runs of the 74-cell case").

Usage:
  /usr/bin/python3 tools/plot_mesh_health.py RUN [RUN ...] [--label NAME ...] [--out PNG]

Each RUN is a run directory (its capsules.csv is read: columns min_angle, max_curvature,
max_tension and volume, docs/output.md). The steps that went unstable and were taken again in
sub-steps (the "retry N: ... (t = T)" lines of RUN/log.txt, time.on_instability) are marked on
each curve with a cross. --label names the runs in the legend (default: the directory's name). Output: --out, default RUN/plots/mesh_health.png of the first run.
Uses Debian's python3-numpy and python3-matplotlib (Agg backend, no display).
"""
import argparse
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def worst_per_row(csv):
    """Per output time: min angle [deg], max curvature [1/a], max tension [G_s], max |dV/V0| [%]."""
    d = np.genfromtxt(csv, delimiter=",", names=True)
    t = d["t"]
    times = np.unique(t)
    v0 = {}
    for c, v, tt in zip(d["capsule"], d["volume"], t):
        if c not in v0:
            v0[c] = v
    dv = np.array([abs(v / v0[c] - 1.0) for c, v in zip(d["capsule"], d["volume"])])
    rows = []
    for time in times:
        m = t == time
        rows.append((np.degrees(d["min_angle"][m].min()), d["max_curvature"][m].max(), d["max_tension"][m].max(),
                     100.0 * dv[m].max()))
    return times, np.array(rows)


def retry_times(log):
    """The times of the steps a run took again in sub-steps (its log's retry lines); [] without a log."""
    if not os.path.exists(log):
        return []
    times = []
    with open(log) as f:
        for line in f:
            m = re.search(r"  retry \d+: the run went unstable at step \d+ \(t = ([-+0-9.eE]+)\)", line)
            if m:
                times.append(float(m.group(1)))
    return times


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", help="run directories")
    p.add_argument("--label", action="append", default=[], help="legend name of each run, in order")
    p.add_argument("--out", help="PNG to write (default RUN/plots/mesh_health.png)")
    a = p.parse_args()
    fig, ax = plt.subplots(1, 4, figsize=(16, 3.6))
    titles = ["smallest triangle angle [deg]", "largest |curvature| [1/a]", "largest tension [G_s]",
              "largest |volume change| [%]"]
    for k, run in enumerate(a.runs):
        t, w = worst_per_row(os.path.join(run, "capsules.csv"))
        label = a.label[k] if k < len(a.label) else os.path.basename(os.path.normpath(run))
        retries = np.array(retry_times(os.path.join(run, "log.txt")))
        for j in range(4):
            line, = ax[j].plot(t, w[:, j], lw=1, label=label if not len(retries) else f"{label} ({len(retries)} retries x)")
            if len(retries):
                ax[j].plot(retries, np.interp(retries, t, w[:, j]), "x", ms=4, color=line.get_color())
    for j in range(4):
        ax[j].set_title(titles[j], fontsize=10)
        ax[j].set_xlabel("shear-rate time")
        ax[j].grid(alpha=0.3)
    ax[0].legend(fontsize=8)
    fig.tight_layout()
    out = a.out or os.path.join(a.runs[0], "plots", "mesh_health.png")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
