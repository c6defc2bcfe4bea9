#!/usr/bin/python3
"""Phase diagram of a sweep in the style of Le & Tan 2014, Fig. 10: viscosity
ratio lambda on the x axis, 1/G on the y axis (log scales), one marker per
motion regime of capsule 0, from the table `capsflow sweep` writes.

Usage: /usr/bin/python3 tools/plot_phase_diagram.py ROOT/sweep.csv [OUT.png]
        [--lambda-column KEY] [--g-column KEY]
Default OUT: phase_diagram.png next to sweep.csv. The lambda and G columns
are found by their parameter keys (default: the column whose name ends in
'viscosity_ratio', and the one ending in '.G'). Cases that did not finish
are drawn as small grey crosses. Uses Debian's python3-numpy/matplotlib.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# marker, colour, label per regime (analysis/motion, docs/analysis.md)
REGIMES = {
    "swinging": ("o", "tab:blue", "swinging"),
    "steady": ("o", "tab:cyan", "steady tank-treading"),
    "tumbling": ("s", "tab:red", "tumbling"),
    "transient": ("^", "tab:purple", "swinging → tumbling"),
    "intermittent": ("D", "tab:green", "intermittent"),
    "undetermined": ("?", "tab:gray", "undetermined"),
}


def pick_column(names, wanted, suffix):
    if wanted:
        if wanted not in names:
            sys.exit(f"no column '{wanted}' in the sweep table (columns: {', '.join(names)})")
        return wanted
    for n in names:
        if n.endswith(suffix):
            return n
    sys.exit(f"no column ending in '{suffix}' in the sweep table; name it with an option")


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def main(argv):
    args, lam_col, g_col = [], None, None
    it = iter(argv)
    for a in it:
        if a == "--lambda-column":
            lam_col = next(it, None)
        elif a == "--g-column":
            g_col = next(it, None)
        elif a in ("-h", "--help"):
            print(__doc__)
            return 0
        else:
            args.append(a)
    if not args:
        sys.exit(__doc__)
    table = args[0]
    out = args[1] if len(args) > 1 else os.path.join(os.path.dirname(os.path.abspath(table)), "phase_diagram.png")
    with open(table, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{table}: no cases")
    names = list(rows[0].keys())
    lam_col = pick_column(names, lam_col, "viscosity_ratio")
    g_col = pick_column(names, g_col, ".G")

    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    seen = set()
    for r in rows:
        lam, g = number(r[lam_col]), number(r[g_col])
        if not (lam > 0 and g > 0):
            continue
        if r.get("status") != "finished":
            ax.plot(lam, 1 / g, "x", color="0.6", ms=5)
            continue
        regime = r.get("regime") or "undetermined"
        marker, colour, label = REGIMES.get(regime, REGIMES["undetermined"])
        kw = {"label": label} if regime not in seen else {}
        seen.add(regime)
        if marker == "?":
            ax.plot(lam, 1 / g, "x", color=colour, ms=8, **kw)
        else:
            ax.plot(lam, 1 / g, marker, color=colour, ms=9, mfc="none" if regime == "steady" else colour, **kw)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"viscosity ratio $\lambda$")
    ax.set_ylabel(r"$1/G$")
    ax.set_title("motion regimes of capsule 0")
    ax.grid(alpha=0.3, which="both")
    if seen:
        ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
