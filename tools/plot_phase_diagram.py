#!/usr/bin/python3
"""Phase diagram of a sweep in the style of Le & Tan 2014, Fig. 10: viscosity
ratio lambda on the x axis, 1/G on the y axis (log scales), one marker per
motion regime of capsule 0, from the table `capsflow sweep` writes.

Usage: /usr/bin/python3 tools/plot_phase_diagram.py ROOT/sweep.csv [OUT.png]
        [--lambda-column KEY] [--g-column KEY] [--table TABLE.md]
Default OUT: phase_diagram.png next to sweep.csv. The lambda and G columns
are found by their parameter keys (default: the column whose name ends in
'viscosity_ratio', and the one ending in '.G'). Cases that did not finish
are drawn as small grey crosses. A case whose regime changed during the run
(the table's `sequence` column, e.g. "tumbling -> swinging") gets a black
ring round its marker and the sequence written beside it, with the time of
the change (`changed_at`). --table also writes the grid as a Markdown table
(rows G, columns lambda): the regime, then mean inclination +- swing
amplitude [rad] and period T [1/shear rate] (of a half turn when tumbling),
and a regime change with its time. Uses Debian's python3-numpy/matplotlib.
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


def cell_text(r):
    """One case of the Markdown table."""
    if r.get("status") != "finished":
        return r.get("status") or "–"
    regime = r.get("regime") or "undetermined"
    theta, amp, period = number(r.get("mean_theta", "")), number(r.get("swing_amplitude", "")), number(r.get("period", ""))
    parts = []
    if regime in ("swinging", "intermittent", "transient") and theta == theta:
        parts.append(f"{theta:.2f} ± {amp:.2f}" if amp == amp else f"{theta:.2f}")
    if period == period:
        parts.append(f"T = {period:.1f}")
    text = regime + (f" ({', '.join(parts)})" if parts else "")
    sequence = (r.get("sequence") or "").strip()
    when = number(r.get("changed_at") or "")
    if sequence:
        text += f"; {sequence}" + (f" at {when:.1f}" if when == when else "")
    return text


def write_table(rows, lam_col, g_col, path):
    lams = sorted({number(r[lam_col]) for r in rows if number(r[lam_col]) > 0})
    gs = sorted({number(r[g_col]) for r in rows if number(r[g_col]) > 0})
    cells = {(number(r[lam_col]), number(r[g_col])): cell_text(r) for r in rows}
    lines = ["| G \\ λ | " + " | ".join(f"{x:g}" for x in lams) + " |", "|---" * (len(lams) + 1) + "|"]
    for g in gs:
        lines.append(f"| {g:g} | " + " | ".join(cells.get((x, g), "–") for x in lams) + " |")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(path)


def main(argv):
    args, lam_col, g_col, table_out = [], None, None, None
    it = iter(argv)
    for a in it:
        if a == "--lambda-column":
            lam_col = next(it, None)
        elif a == "--g-column":
            g_col = next(it, None)
        elif a == "--table":
            table_out = next(it, None)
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
    if table_out:
        write_table(rows, lam_col, g_col, table_out)

    fig, ax = plt.subplots(figsize=(5.5, 5.2))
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
        sequence = (r.get("sequence") or "").strip()
        if sequence and regime in ("swinging", "tumbling"):  # a start-up of the other regime first
            kw = {"label": "regime changed during the run"} if "changed" not in seen else {}
            seen.add("changed")
            ax.plot(lam, 1 / g, "o", mfc="none", mec="black", ms=15, mew=1.2, **kw)
            when = number(r.get("changed_at") or "")
            short = sequence.replace("swinging", "S").replace("tumbling", "T").replace(" ", "")
            short = short.replace("<->", "\u2194").replace("->", "\u2192")
            text = short + (f" ({when:.0f})" if when == when else "")
            ax.annotate(text, (lam, 1 / g), textcoords="offset points", xytext=(7, 5), fontsize=7)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"viscosity ratio $\lambda$")
    ax.set_ylabel(r"$1/G$")
    ax.set_title("motion regimes of capsule 0")
    ax.grid(alpha=0.3, which="both")
    if seen:
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, frameon=False)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
