#!/usr/bin/python3
"""The order of the steady deformation D in the grid spacing, per velocity correction (issue #20).

Reads the runs of `make validate` group ib_order, ROOT/ib_<correction>_G<G>_<n>/capsules.csv
(a neo-Hookean sphere in the 10a box, 5120 elements, n^3 grids), takes the mean D over a window
of shear times, and for each G and correction fits D(h) = D_inf + c h^p through the three finest
grids it has (p from the ratio of successive differences; Richardson with p = 2 when the
differences do not shrink monotonically). Prints a Markdown table with the deviation at 64^3 from the correction's
own D_inf and from that of `full` (the best estimate of the h -> 0 value), and draws D against h.

    /usr/bin/python3 tools/ib_order_report.py runs/validate [--window 4 6] [--figure docs/figures/validation_ib_order.png]
"""
import argparse
import csv
import glob
import os
import re
import sys

BOX = 10.0
CORRECTIONS = ["none", "smoothing", "full"]


def steady(run, window):
    """Mean D over the window, and the volume leak the volume correction repaired there per unit
    time, |dV/dt| / V = (A / V) d(volume_shift)/dt (volume_shift: the rms normal displacement it
    imposed, summed over the steps; None without the columns)."""
    path = os.path.join(run, "capsules.csv")
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if window[0] <= float(r["t"]) <= window[1]]
    if not rows:
        raise ValueError(f"{path}: no rows with {window[0]} <= t <= {window[1]}")
    d = sum(float(r["D"]) for r in rows) / len(rows)
    leak = None
    first, last = rows[0], rows[-1]
    if all(k in first for k in ("volume_shift", "area", "volume")) and float(last["t"]) > float(first["t"]):
        rate = (float(last["volume_shift"]) - float(first["volume_shift"])) / (float(last["t"]) - float(first["t"]))
        leak = rate * float(last["area"]) / float(last["volume"])
    return d, leak


def fit(hs, ds):
    """D_inf and p from the three finest points (hs decreasing); p = None when no order can be read."""
    (h1, d1), (h2, d2), (h3, d3) = list(zip(hs, ds))[-3:]
    ratio = (d1 - d2) / (d2 - d3) if d2 != d3 else float("inf")
    f = lambda p: (h1**p - h2**p) / (h2**p - h3**p) - ratio
    p = None
    if 0 < ratio < float("inf") and f(0.5) * f(8.0) < 0:
        lo, hi = 0.5, 8.0
        for _ in range(100):
            mid = 0.5 * (lo + hi)
            if f(lo) * f(mid) <= 0:
                hi = mid
            else:
                lo = mid
        p = 0.5 * (lo + hi)
    q = p if p is not None else 2.0
    return d3 + (d3 - d2) / ((h2 / h3) ** q - 1.0), p


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("root")
    ap.add_argument("--window", nargs=2, type=float, default=[4.0, 6.0])
    ap.add_argument("--figure")
    a = ap.parse_args()
    data = {}  # (G, correction) -> {n: D}
    leaks = {}  # (G, correction) -> {n: |dV/dt| / V}
    for run in glob.glob(os.path.join(a.root, "ib_*_G*_*")):
        m = re.fullmatch(r"ib_(none|smoothing|full)_G([0-9.]+)_([0-9]+)", os.path.basename(run))
        if not m or not os.path.isdir(run):
            continue
        try:
            key, n = (float(m.group(2)), m.group(1)), int(m.group(3))
            data.setdefault(key, {})[n], leak = steady(run, a.window)
            if leak is not None:
                leaks.setdefault(key, {})[n] = leak
        except (OSError, ValueError, KeyError) as e:
            print(f"ib_order_report: skipped {run}: {e}", file=sys.stderr)
    if not data:
        sys.exit(f"ib_order_report: no ib_<correction>_G<G>_<n> runs under {a.root}")
    Gs = sorted({g for g, _ in data})
    sizes = sorted({n for d in data.values() for n in d})
    print(f"Steady D (mean over {a.window[0]:g} <= t <= {a.window[1]:g}), NH sphere, box {BOX:g}a, 5120 elements.\n")
    print("| G | correction | " + " | ".join(f"{n}³" for n in sizes) + " | order p | D(h→0) | 64³ vs own D(h→0) | 64³ vs full's D(h→0) |")
    print("|---|---|" + "---|" * len(sizes) + "---|---|---|---|")
    fits = {}
    for G in Gs:
        for c in CORRECTIONS:
            d = data.get((G, c), {})
            ns = sorted(d)
            if len(ns) >= 3:
                fits[(G, c)] = fit([BOX / n for n in ns], [d[n] for n in ns])
        best = fits.get((G, "full"))
        for c in CORRECTIONS:
            d = data.get((G, c))
            if not d:
                continue
            cells = " | ".join(f"{d[n]:.4f}" if n in d else "–" for n in sizes)
            dinf, p = fits.get((G, c), (None, None))
            own = f"{100 * (d[64] / dinf - 1):+.1f} %" if dinf and 64 in d else "–"
            vs = f"{100 * (d[64] / best[0] - 1):+.1f} %" if best and 64 in d else "–"
            order = f"{p:.1f}" if p else "–"
            print(f"| {G:g} | {c} | {cells} | {order} | {dinf:.4f} | {own} | {vs} |" if dinf else f"| {G:g} | {c} | {cells} | – | – | – | – |")
    if leaks:
        print(f"\nVolume leak that the volume correction repaired, |dV/dt| / V per unit shear time (same window):\n")
        print("| G | correction | " + " | ".join(f"{n}³" for n in sizes) + " |")
        print("|---|---|" + "---|" * len(sizes))
        for G in Gs:
            for c in CORRECTIONS:
                if (G, c) in leaks:
                    row = leaks[(G, c)]
                    print(f"| {G:g} | {c} | " + " | ".join(f"{row[n]:.1e}" if n in row else "–" for n in sizes) + " |")
    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, len(Gs), figsize=(3.6 * len(Gs), 3.4), squeeze=False)
        for ax, G in zip(axes[0], Gs):
            for c, style in zip(CORRECTIONS, ("o-", "s-", "^-")):
                d = data.get((G, c), {})
                ns = sorted(d)
                ax.plot([BOX / n for n in ns], [d[n] for n in ns], style, label=c, ms=4)
            if (G, "full") in fits:
                ax.axhline(fits[(G, "full")][0], color="k", lw=0.8, ls="--", label="full, h → 0")
            if 6.25 * G < 1.1 * max(max(d.values()) for (g, _), d in data.items() if g == G):  # small-G theory, where it is near
                ax.axhline(6.25 * G, color="grey", lw=0.8, ls=":", label="(25/4) G")
            ax.set_xlim(left=0)
            ax.set_title(f"G = {G:g}")
            ax.set_xlabel("h [a]")
        axes[0][0].set_ylabel("steady D")
        axes[0][0].legend(fontsize=7)
        fig.tight_layout()
        os.makedirs(os.path.dirname(os.path.abspath(a.figure)), exist_ok=True)
        fig.savefig(a.figure, dpi=120)
        print(f"\nfigure: {a.figure}")


if __name__ == "__main__":
    main()
