#!/usr/bin/python3
"""Tables and figures of the single-capsule validation runs (make validate).

Usage: /usr/bin/python3 tools/validation_report.py ROOT [--figures DIR] > report.md

ROOT holds the run directories written by scripts/validate.sh:
  sphere_G<G>        neo-Hookean sphere, lambda = 1, no bending, 64^3 / 5120 elements
  sphere_fine_G<G>   the same at 96^3 / 8192 elements
  fig8_<N>           the paper's Fig. 8 case (lambda = 2, G = 0.1, bending 0.01, Re = 0.01) at N^3
Prints markdown tables (steady D and theta against the published values, hit
or miss; volume drift per unit shear time; wall time) and writes
validation_sphere.png, validation_small_G.png and validation_fig8.png.
Reference values: ../shared/docs/validation.md section 4 (RP98: Ramanujan &
Pozrikidis 1998; DB08: Doddi & Bagchi 2008; small-deformation theory
D = (25/4) G, Barthes-Biesel & Rallison 1981).
"""
import argparse
import glob
import json
import math
import os
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# Published steady D in the paper's G (Ca = 3G): the band that counts as a hit.
BANDS = {0.05: (0.255, 0.285, "RP98 0.261-0.264, DB08 0.275-0.279"),
         0.1: (0.37, 0.40, "RP98 0.384-0.386, DB08 0.391-0.392")}


class Run:
    def __init__(self, path):
        self.path = path
        self.name = os.path.basename(path)
        with open(os.path.join(path, "config.toml"), "rb") as f:
            self.config = tomllib.load(f)
        with open(os.path.join(path, "summary.json")) as f:
            self.summary = json.load(f)
        data = np.genfromtxt(os.path.join(path, "capsules.csv"), delimiter=",", names=True)
        self.data = np.atleast_1d(data)
        cap = self.config["capsule"][0]
        self.G = cap["G"] if "G" in cap else cap["Ca"] / 3.0
        self.cells = self.config["grid"]["cells"][0]
        base = cap.get("base", "icosahedron")
        self.elements = (20 if base == "icosahedron" else 8) * 4 ** cap.get("level", 4)

    @property
    def finished(self):
        return self.summary.get("status") == "finished"

    def steady(self, column, window=2.0):
        """Mean of a column over the last `window` units of time, and its last value."""
        t = self.data["t"]
        keep = t >= t[-1] - window
        return float(np.mean(self.data[column][keep])), float(self.data[column][-1])

    def volume_drift_rate(self):
        v = self.data["volume"]
        t = self.data["t"]
        return (v[-1] / v[0] - 1.0) / (t[-1] - t[0])

    def wall_per_unit_time(self):
        return self.summary["wall_seconds"] / max(self.summary["t"], 1e-300)


def load(root, prefix):
    runs = []
    for path in sorted(glob.glob(os.path.join(root, prefix + "*"))):
        if os.path.isdir(path) and os.path.exists(os.path.join(path, "capsules.csv")):
            try:
                runs.append(Run(path))
            except (OSError, ValueError, KeyError) as e:
                print(f"<!-- skipped {path}: {e} -->")
    return runs


def verdict(G, D):
    if G in BANDS:
        lo, hi, _ = BANDS[G]
        if D < lo:
            return f"**miss** ({D - lo:+.4f} below)"
        if D > hi:
            return f"**miss** ({D - hi:+.4f} above)"
        return "**hit**"
    theory = 6.25 * G
    return f"{100 * (D / theory - 1):+.1f} % vs (25/4)G"


def sphere_table(runs):
    print("## NH sphere, lambda = 1, no bending (items 1, 3, 4)\n")
    print("| run | G | grid / elements | t_end | D (mean last 2) | D (last) | theta/pi | reference | verdict |"
          " volume drift per unit t | wall s per unit t |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in sorted(runs, key=lambda r: (r.G, r.cells)):
        D, D_last = r.steady("D")
        th, _ = r.steady("theta")
        ref = BANDS[r.G][2] if r.G in BANDS else f"theory {6.25 * r.G:.4f}"
        status = "" if r.finished else f" ({r.summary.get('status')})"
        print(f"| {r.name}{status} | {r.G:g} | {r.cells}^3 / {r.elements} | {r.data['t'][-1]:.3g} | {D:.4f} |"
              f" {D_last:.4f} | {th / math.pi:.3f} | {ref} | {verdict(r.G, D)} | {r.volume_drift_rate():.2e} |"
              f" {r.wall_per_unit_time():.2f} |")
    print()


def observed_order(h, D):
    """Least-squares fit D = D_inf + C h^p over a grid of p; returns (p, D_inf, C)."""
    best = None
    for p in np.linspace(0.25, 4.0, 376):
        A = np.vstack([np.ones_like(h), h ** p]).T
        coef, *_ = np.linalg.lstsq(A, D, rcond=None)
        res = float(np.sum((A @ coef - D) ** 2))
        if best is None or res < best[0]:
            best = (res, p, coef[0], coef[1])
    return best[1], best[2], best[3]


def correction_of(run):
    """fig8_<n> is the plain interpolation; fig8_<correction>_<n> a velocity correction."""
    parts = os.path.basename(run.path).split("_")
    return parts[1] if len(parts) == 3 else "none"


def fig8_table(runs, correction="none"):
    print("## The paper's Fig. 8 case: lambda = 2, G = 0.1, bending 0.01, Re = 0.01 (item 2),"
          f" velocity correction {correction}\n")
    print("| grid / elements | h [a] | D(t_end) | theta(t_end)/pi | D mean over last 1 | volume drift per unit t |"
          " wall s per unit t | status |")
    print("|---|---|---|---|---|---|---|---|")
    runs = sorted(runs, key=lambda r: r.cells)
    for r in runs:
        D, D_last = r.steady("D", 1.0)
        h = r.config["domain"]["size"][0] / r.cells
        print(f"| {r.cells}^3 / {r.elements} | {h:.4f} | {D_last:.4f} | {r.data['theta'][-1] / math.pi:.4f} |"
              f" {D:.4f} | {r.volume_drift_rate():.2e} | {r.wall_per_unit_time():.1f} | {r.summary.get('status')} |")
    done = [r for r in runs if r.finished]
    if len(done) >= 3:
        h = np.array([r.config["domain"]["size"][0] / r.cells for r in done])
        D = np.array([r.steady("D", 1.0)[0] for r in done])
        steps = np.diff(D)
        monotone = bool(np.all(steps > 0) or np.all(steps < 0))
        print("\nChanges of D (mean over the last unit of time) from one resolution to the next: "
              + ", ".join(f"{a.cells}^3 -> {b.cells}^3: {d:+.4f}" for a, b, d in zip(done, done[1:], steps)) + ".")
        p, D_inf, C = observed_order(h, D)
        at_edge = p <= 0.25 + 1e-9 or p >= 4.0 - 1e-9
        if monotone and not at_edge:
            print(f"Observed convergence, fit D = D_inf + C h^p over {len(done)} resolutions: p = {p:.2f},"
                  f" D_inf = {D_inf:.4f}, C = {C:.4f}.")
        else:
            print(f"No observed order: the sequence is {'monotone' if monotone else 'not monotone'} and the"
                  f" power-law fit ends at the edge of its range (p = {p:.2f}); the finest two differ by"
                  f" {abs(steps[-1]):.4f} ({100 * abs(steps[-1]) / D[-1]:.2f} %).")
    print()


def plot_sphere(runs, out):
    fig, (ax_d, ax_t) = plt.subplots(1, 2, figsize=(11, 4.2))
    colours = {}
    for r in sorted(runs, key=lambda r: (r.G, r.cells)):
        c = colours.setdefault(r.G, f"C{len(colours)}")
        style = "-" if r.cells <= 64 else "--"
        label = f"G = {r.G:g}, {r.cells}^3"
        ax_d.plot(r.data["t"], r.data["D"], style, color=c, label=label)
        ax_t.plot(r.data["t"], r.data["theta"] / math.pi, style, color=c, label=label)
    for G, (lo, hi, _) in BANDS.items():
        ax_d.axhspan(lo, hi, color=colours.get(G, "grey"), alpha=0.12)
    ax_d.set_xlabel(r"$\dot\gamma t$")
    ax_d.set_ylabel(r"$D_{xy}$")
    ax_t.set_xlabel(r"$\dot\gamma t$")
    ax_t.set_ylabel(r"$\theta/\pi$")
    ax_d.set_title("NH sphere, $\\lambda$ = 1, $\\hat\\kappa_B$ = 0 (bands: published steady D)")
    ax_t.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "validation_sphere.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for cells, marker in ((64, "o"), (96, "s")):
        sel = sorted([r for r in runs if r.cells == cells], key=lambda r: r.G)
        if sel:
            ax.plot([r.G for r in sel], [r.steady("D")[0] for r in sel], marker, label=f"capsflow {cells}^3")
    g = np.linspace(0, 0.2, 50)
    ax.plot(g, 6.25 * g, "k:", label="(25/4) G, small deformation")
    for G, (lo, hi, _) in BANDS.items():
        ax.errorbar([G], [(lo + hi) / 2], yerr=[(hi - lo) / 2], fmt="none", ecolor="k", capsize=4)
    ax.set_xlabel("G")
    ax.set_ylabel("steady $D_{xy}$")
    ax.set_ylim(0, 0.6)
    ax.legend(fontsize=8)
    ax.set_title("steady D vs G (bars: published bands)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "validation_small_G.png"), dpi=120)
    plt.close(fig)


def plot_fig8(runs, out):
    fig, (ax_d, ax_t) = plt.subplots(1, 2, figsize=(11, 4.2))
    for r in sorted(runs, key=lambda r: r.cells):
        label = f"{r.cells}^3 / {r.elements}"
        ax_d.plot(r.data["t"], r.data["D"], label=label)
        ax_t.plot(r.data["t"], r.data["theta"] / math.pi, label=label)
    ax_d.set_xlabel(r"$\dot\gamma t$")
    ax_d.set_ylabel(r"$D_{xy}$")
    ax_t.set_xlabel(r"$\dot\gamma t$")
    ax_t.set_ylabel(r"$\theta/\pi$")
    ax_d.set_title("Fig. 8 case: $\\lambda$ = 2, G = 0.1, $\\hat\\kappa_B$ = 0.01, Re = 0.01")
    ax_d.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "validation_fig8.png"), dpi=120)
    plt.close(fig)


def lambda_table(runs):
    """ib_lambda group: D(t = 1) at lambda = 5 per velocity correction (rows) and grid (columns)."""
    by = {}
    for r in runs:
        if r.summary.get("status") != "finished":
            continue
        _, correction, n = os.path.basename(r.path).split("_")
        by.setdefault(correction, {})[int(n)] = r.data["D"][-1]
    sizes = sorted({n for row in by.values() for n in row})
    print("\n## Velocity corrections at lambda = 5: D(t = 1), 8a box, 5120 elements\n")
    print("| correction | " + " | ".join(f"{n}^3" for n in sizes) + " |")
    print("|---|" + "---|" * len(sizes))
    for correction in ("none", "smoothing", "full"):
        if correction in by:
            cells = [f"{by[correction][n]:.4f}" if n in by[correction] else "–" for n in sizes]
            print(f"| {correction} | " + " | ".join(cells) + " |")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("root")
    p.add_argument("--figures", default=None, help="directory for the PNGs (default: ROOT)")
    a = p.parse_args()
    out = a.figures or a.root
    os.makedirs(out, exist_ok=True)
    spheres = load(a.root, "sphere_")
    fig8 = load(a.root, "fig8_")
    print(f"# Validation report ({a.root})\n")
    if spheres:
        sphere_table(spheres)
        plot_sphere(spheres, out)
    for correction in ("none", "smoothing", "full"):
        group = [r for r in fig8 if correction_of(r) == correction]
        if group:
            fig8_table(group, correction)
    plain = [r for r in fig8 if correction_of(r) == "none"]
    if plain:  # the figure of docs/validation.md section 2 is of the plain interpolation
        plot_fig8(plain, out)
    lam = load(a.root, "ibl_")
    if lam:
        lambda_table(lam)
    if not spheres and not fig8 and not lam:
        raise SystemExit(f"no validation runs under {a.root}")


if __name__ == "__main__":
    main()
