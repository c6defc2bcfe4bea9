#!/usr/bin/python3
"""Plot D(t) and theta(t) of every capsule of a run: RUN/plots/deformation.png.

Usage: /usr/bin/python3 tools/plot_capsules.py RUN_DIR [RUN_DIR ...]
Several run directories are drawn on the same axes (e.g. a grid-convergence
series). Uses Debian's python3-numpy and python3-matplotlib.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_capsules(run):
    path = os.path.join(run, "capsules.csv")
    data = np.genfromtxt(path, delimiter=",", names=True)
    return np.atleast_1d(data)


def main(runs):
    if not runs:
        sys.exit(__doc__)
    fig, (ax_d, ax_t) = plt.subplots(1, 2, figsize=(10, 4))
    for run in runs:
        data = read_capsules(run)
        for c in np.unique(data["capsule"]).astype(int):
            rows = data[data["capsule"] == c]
            label = f"{os.path.basename(os.path.normpath(run))}, capsule {c}"
            ax_d.plot(rows["t"], rows["D"], label=label)
            ax_t.plot(rows["t"], rows["theta"] / np.pi, label=label)
    ax_d.set_xlabel(r"$\dot\gamma t$")
    ax_d.set_ylabel(r"Taylor deformation $D_{xy}$")
    ax_t.set_xlabel(r"$\dot\gamma t$")
    ax_t.set_ylabel(r"inclination $\theta / \pi$")
    for ax in (ax_d, ax_t):
        ax.grid(alpha=0.3)
    ax_d.legend(fontsize=8)
    fig.tight_layout()
    out_dir = os.path.join(runs[0], "plots")
    os.makedirs(out_dir, exist_ok=True)
    out = os.path.join(out_dir, "deformation.png")
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main(sys.argv[1:])
