#!/usr/bin/python3
"""D and theta against time from capsules.csv, several runs overlaid.

Usage:
  /usr/bin/python3 tools/plot_timeseries.py RUN_OR_CSV [RUN_OR_CSV ...]
      [--label NAME ...] [--capsule C] [--reference FILE[:LABEL] ...] [--out PNG]

Each input is a run directory (its capsules.csv is read) or a capsules.csv
file; --label names them in the legend (default: the run directory's name).
--capsule draws only capsule C (default: every capsule). --reference adds
literature points from a CSV with a header naming the columns t and D and/or
theta (radians) or theta_over_pi; the optional LABEL names them (default: the
file name). Output: --out, default RUN/plots/timeseries.png of the first input.
Columns are read by name (docs/output.md), so added columns do not matter.
Uses Debian's python3-numpy and python3-matplotlib (Agg backend, no display).
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def capsules_csv(path):
    return os.path.join(path, "capsules.csv") if os.path.isdir(path) else path


def run_name(path):
    path = os.path.normpath(path)
    if not os.path.isdir(path):
        path = os.path.dirname(path) or path
    return os.path.basename(os.path.abspath(path))


def read_table(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    return np.atleast_1d(data)


def plot_reference(spec, ax_d, ax_t):
    path, _, label = spec.partition(":")
    data = read_table(path)
    names = data.dtype.names
    label = label or os.path.basename(path)
    style = dict(linestyle="none", marker="o", markersize=4, markerfacecolor="none", color="k", label=label)
    if "D" in names:
        ax_d.plot(data["t"], data["D"], **style)
    if "theta_over_pi" in names:
        ax_t.plot(data["t"], data["theta_over_pi"], **style)
    elif "theta" in names:
        ax_t.plot(data["t"], data["theta"] / np.pi, **style)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("inputs", nargs="+", help="run directories or capsules.csv files")
    p.add_argument("--label", action="append", default=[], help="legend name of each input, in order")
    p.add_argument("--capsule", type=int, help="only this capsule")
    p.add_argument("--reference", action="append", default=[], help="literature points: FILE[:LABEL]")
    p.add_argument("--out", help="PNG to write (default RUN/plots/timeseries.png)")
    a = p.parse_args(argv)

    fig, (ax_d, ax_t) = plt.subplots(1, 2, figsize=(10, 4))
    for n, inp in enumerate(a.inputs):
        data = read_table(capsules_csv(inp))
        name = a.label[n] if n < len(a.label) else run_name(inp)
        capsules = np.unique(data["capsule"]).astype(int)
        for c in capsules:
            if a.capsule is not None and c != a.capsule:
                continue
            rows = data[data["capsule"] == c]
            label = name if len(capsules) == 1 else f"{name}, capsule {c}"
            ax_d.plot(rows["t"], rows["D"], label=label)
            ax_t.plot(rows["t"], rows["theta"] / np.pi, label=label)
    for spec in a.reference:
        plot_reference(spec, ax_d, ax_t)
    ax_d.set_xlabel(r"$\dot\gamma t$")
    ax_d.set_ylabel(r"Taylor deformation $D_{xy}$")
    ax_t.set_xlabel(r"$\dot\gamma t$")
    ax_t.set_ylabel(r"inclination $\theta / \pi$")
    for ax in (ax_d, ax_t):
        ax.grid(alpha=0.3)
    ax_d.legend(fontsize=8)
    fig.tight_layout()
    out = a.out
    if out is None:
        first = a.inputs[0] if os.path.isdir(a.inputs[0]) else os.path.dirname(os.path.abspath(a.inputs[0]))
        out = os.path.join(first, "plots", "timeseries.png")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main(sys.argv[1:])
