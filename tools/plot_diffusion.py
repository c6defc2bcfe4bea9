#!/usr/bin/python3
"""Plot the displacement variances of a suspension like the paper's Fig. 20.

Usage: /usr/bin/python3 tools/plot_diffusion.py RUN_DIR [--out FILE.png]

Reads RUN/analysis/diffusion.csv and diffusion.json (written by
`capsflow analyze RUN_DIR`) and draws sigma^2 against the lag t - t_ref on
log-log axes, with the fitted power laws sigma^2 ~ lag^alpha over the fit
window. Our y is wall-normal (the paper's z), our z the vorticity direction
(the paper's y); the legend says both. Writes RUN/plots/diffusion.png unless
--out is given. Uses Debian's python3-numpy and python3-matplotlib.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LABELS = {
    "y": r"$\sigma_y^2$ wall-normal (paper: $\sigma_z^2$)",
    "z": r"$\sigma_z^2$ vorticity (paper: $\sigma_y^2$)",
    "x": r"$\sigma_x^2$ flow",
}


def main(argv):
    if not argv or argv[0].startswith("-"):
        sys.exit(__doc__)
    run = argv[0]
    out = os.path.join(run, "plots", "diffusion.png")
    if "--out" in argv:
        out = argv[argv.index("--out") + 1]
    data = np.atleast_1d(np.genfromtxt(os.path.join(run, "analysis", "diffusion.csv"), delimiter=",", names=True))
    with open(os.path.join(run, "analysis", "diffusion.json")) as f:
        fit = json.load(f)
    lo, hi = fit["window"]
    keep = data["lag"] > 0
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for axis, style in (("y", "-"), ("z", "--"), ("x", ":")):
        s2 = data[f"sigma2_{axis}"][keep]
        lag = data["lag"][keep]
        pos = s2 > 0
        if not pos.any():
            continue
        line, = ax.loglog(lag[pos], s2[pos], style, label=LABELS[axis], alpha=0.4 if axis == "x" else 1.0)
        alpha = fit[f"alpha_{axis}"]["value"]
        inside = pos & (lag >= lo) & (lag <= hi)
        if axis != "x" and inside.sum() >= 2 and np.isfinite(alpha):
            # The power law through the window's points (geometric mean), slope alpha.
            l0 = np.exp(np.mean(np.log(lag[inside])))
            s0 = np.exp(np.mean(np.log(s2[inside])))
            lw = np.array([lo if lo > 0 else lag[inside][0], hi])
            ci = fit[f"alpha_{axis}"]["ci95"]
            ax.loglog(lw, s0 * (lw / l0) ** alpha, color=line.get_color(), lw=3, alpha=0.35,
                      label=rf"fit: $\alpha_{axis}$ = {alpha:.2f} [{ci[0]:.2f}, {ci[1]:.2f}]")
    ax.set_xlabel(r"$\dot\gamma (t - t_{ref})$, $t_{ref}$ = " + f"{fit['t_ref']:g}")
    ax.set_ylabel(r"$\sigma^2 / a^2$ (eq. 4.1)")
    ax.set_title(f"{fit['capsules']} capsules; fits over [{lo:g}, {hi:g}]")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(out)


if __name__ == "__main__":
    main(sys.argv[1:])
