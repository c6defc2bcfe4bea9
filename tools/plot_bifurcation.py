#!/usr/bin/python3
"""Trajectory-bifurcation point y0c against the channel height Ly/a, one
curve per G, in the style of Le & Tan 2014, Figs. 14 and 17, from one or
more tables `capsflow bifurcate` writes (lengths are in units of a, so the
Ly column is Ly/a).

Usage: /usr/bin/python3 tools/plot_bifurcation.py ROOT/bifurcation.csv [MORE.csv ...] [-o OUT.png]
Default OUT: bifurcation.png next to the first table. Heights whose
bisection did not converge are left out (and listed on stderr); the error
bars are the final bracket. Uses Debian's python3-numpy/matplotlib.
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    tables, out = [], None
    it = iter(argv)
    for a in it:
        if a == "-o":
            out = next(it, None)
        elif a in ("-h", "--help"):
            print(__doc__)
            return 0
        else:
            tables.append(a)
    if not tables:
        sys.exit(__doc__)
    if out is None:
        out = os.path.join(os.path.dirname(os.path.abspath(tables[0])), "bifurcation.png")
    curves = defaultdict(list)  # G -> [(Ly, y0c, half bracket)]
    for t in tables:
        with open(t, newline="") as f:
            for r in csv.DictReader(f):
                if r.get("converged") != "true" or not r.get("y0c"):
                    print(f"{t}: Ly = {r.get('Ly')}: not converged: {r.get('message')}", file=sys.stderr)
                    continue
                curves[float(r["G"])].append(
                    (float(r["Ly"]), float(r["y0c"]), 0.5 * (float(r["high"]) - float(r["low"]))))
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for g in sorted(curves):
        pts = sorted(curves[g])
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], marker="o", capsize=3,
                    label=f"G = {g:g}")
    ax.set_xlabel(r"$L_y / a$")
    ax.set_ylabel(r"$y_0^c / a$")
    ax.set_title("reversing below, crossing above")
    ax.grid(alpha=0.3)
    if curves:
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
