#!/usr/bin/python3
"""Plot pair trajectories of two-capsule runs, as in Le & Tan 2014, Figs. 12 and 15.

Usage: /usr/bin/python3 tools/plot_trajectories.py [--relative] [-o OUT.png] RUN_DIR [RUN_DIR ...]

Default: y_c against x_c of capsule 0 (both in units of a) for every run on one
plot, x_c unwrapped across the periodic boundary. --relative: the relative
trajectory dy = y0 - y1 against dx = x0 - x1 instead. Each curve is labelled by
the run's initial offset y0 (capsule 0's initial y_c) and, when summary.json has
one, the pair outcome. Output: OUT.png, or RUN_DIR/plots/trajectories.png of the
first run. Uses Debian's python3-numpy and python3-matplotlib (Agg backend).
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def box_length_x(run):
    """Lx from RUN/config.toml ([domain] size = [Lx, Ly, Lz]); None if not found."""
    try:
        with open(os.path.join(run, "config.toml")) as f:
            section = ""
            for line in f:
                line = line.split("#")[0].strip()
                if line.startswith("["):
                    section = line.strip("[]")
                elif section == "domain" and line.startswith("size"):
                    return float(line.split("=")[1].strip().strip("[]").split(",")[0])
    except OSError:
        pass
    return None


def unwrap(x, L):
    """Undo jumps of more than L/2 (a wrapped coordinate); unchanged if already continuous."""
    if L is None or len(x) < 2:
        return x
    jumps = np.diff(x)
    offset = np.concatenate([[0.0], np.cumsum(np.where(jumps > L / 2, -L, np.where(jumps < -L / 2, L, 0.0)))])
    return x + offset


def read_pair(run):
    data = np.atleast_1d(np.genfromtxt(os.path.join(run, "capsules.csv"), delimiter=",", names=True))
    L = box_length_x(run)
    out = []
    for c in (0, 1):
        rows = data[data["capsule"] == c]
        out.append((unwrap(rows["cx"], L), rows["cy"]))
    n = min(len(out[0][0]), len(out[1][0]))
    return [(x[:n], y[:n]) for x, y in out]


def outcome(run):
    try:
        with open(os.path.join(run, "summary.json")) as f:
            return json.load(f).get("pair", {}).get("outcome")
    except (OSError, ValueError):
        return None


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+")
    p.add_argument("--relative", action="store_true", help="dy against dx instead of y_c against x_c")
    p.add_argument("-o", "--output")
    args = p.parse_args(argv)
    fig, ax = plt.subplots(figsize=(7, 4))
    for run in args.runs:
        (x0, y0), (x1, y1) = read_pair(run)
        label = f"$y_0/a$ = {y0[0]:.3g}"
        res = outcome(run)
        if res:
            label += f" ({res})"
        if args.relative:
            ax.plot(x0 - x1, y0 - y1, label=label)
        else:
            ax.plot(x0, y0, label=label)
    if args.relative:
        ax.set_xlabel(r"$\Delta x / a$")
        ax.set_ylabel(r"$\Delta y / a$")
    else:
        ax.set_xlabel(r"$x_c / a$")
        ax.set_ylabel(r"$y_c / a$")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    out = args.output
    if not out:
        out_dir = os.path.join(args.runs[0], "plots")
        os.makedirs(out_dir, exist_ok=True)
        out = os.path.join(out_dir, "trajectories.png")
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main(sys.argv[1:])
