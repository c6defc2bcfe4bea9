#!/usr/bin/python3
"""Streamlines in the shear plane z = 0 from a fluid snapshot (RUN/fields/step_NNNNNN.h5).

Usage:
  /usr/bin/python3 tools/plot_streamlines.py RUN [--step N] [--frame lab|capsule] [--out PNG]

Draws the in-plane velocity (u, v) of the snapshot as streamlines over the
vorticity omega_z [shear rate], with the capsules' cross-sections with z = 0
when a membrane snapshot of the same step exists. A snapshot of the whole
volume (output.fields = "volume") is cut at z = 0 (the mean of the two cell
planes beside it for an even Nz); a shear_plane snapshot is that plane.
--frame capsule subtracts the velocity of capsule 0's centroid, from the time
derivative of cx, cy in capsules.csv, as in the paper's Figs. 13 and 16 (its
shear plane z = Lz/2 is our z = 0). Default step: the last snapshot.
Output: --out, default RUN/plots/streamlines_step_NNNNNN.png. Uses Debian's
numpy, matplotlib and h5py (Agg backend).
"""
import argparse
import glob
import os
import re
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_shapes import capsule_groups, section  # noqa: E402


def steps_in(folder):
    out = {}
    for f in glob.glob(os.path.join(folder, "step_*.h5")):
        m = re.fullmatch(r"step_(\d+)\.h5", os.path.basename(f))
        if m:
            out[int(m.group(1))] = f
    return out


def shear_plane(h5, name):
    """Dataset `name` on z = 0: (ny, nx[, 3])."""
    d = h5[name][()]
    if "z" not in h5:
        return d
    nz = d.shape[0]
    lo, hi = (nz - 1) // 2, nz // 2
    return 0.5 * (d[lo] + d[hi])


def capsule_velocity(run, t):
    """Velocity (u, v) of capsule 0's centroid at time t from capsules.csv (columns by name)."""
    data = np.atleast_1d(np.genfromtxt(os.path.join(run, "capsules.csv"), delimiter=",", names=True))
    rows = data[data["capsule"] == 0]
    if len(rows) < 2:
        return 0.0, 0.0
    ts = rows["t"]
    return (float(np.interp(t, ts, np.gradient(rows["cx"], ts))), float(np.interp(t, ts, np.gradient(rows["cy"], ts))))


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run")
    p.add_argument("--step", type=int, help="snapshot step (default: the last)")
    p.add_argument("--frame", choices=["lab", "capsule"], default="lab")
    p.add_argument("--out", help="PNG to write")
    a = p.parse_args(argv)

    fields = steps_in(os.path.join(a.run, "fields"))
    if not fields:
        raise SystemExit(f"no fluid snapshots in {a.run}/fields (output.fields_every = 0?)")
    step = max(fields) if a.step is None else a.step
    if step not in fields:
        raise SystemExit(f"no fluid snapshot of step {step}; there are {sorted(fields)}")
    with h5py.File(fields[step], "r") as h5:
        t = float(h5.attrs["time"])
        x, y = h5["x"][()], h5["y"][()]
        u = shear_plane(h5, "velocity")
        omega = shear_plane(h5, "vorticity")[..., 2]
    ux, uy = u[..., 0], u[..., 1]
    title = f"shear plane z = 0, step {step}, $\\dot\\gamma t$ = {t:.4g}"
    if a.frame == "capsule":
        cu, cv = capsule_velocity(a.run, t)
        ux, uy = ux - cu, uy - cv
        title += f"\nframe of capsule 0 (u_c = ({cu:.3g}, {cv:.3g}))"

    fig, ax = plt.subplots(figsize=(8, 7))
    mesh = ax.pcolormesh(x, y, omega, shading="auto", cmap="RdBu_r")
    fig.colorbar(mesh, ax=ax, label=r"vorticity $\omega_z$ / $\dot\gamma$")
    ax.streamplot(x, y, ux, uy, color="k", linewidth=0.7, density=1.5, arrowsize=0.8)
    membranes = steps_in(os.path.join(a.run, "capsules"))
    if step in membranes:
        with h5py.File(membranes[step], "r") as h5:
            names = capsule_groups(h5, True) or capsule_groups(h5, False)  # the smooth surfaces if written
            for name in names:
                seg = section(h5[name]["points"][()], h5[name]["triangles"][()].astype(int), 0.0)
                ax.add_collection(LineCollection(seg, colors="C2", linewidths=2))
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(y[0], y[-1])
    ax.set_aspect("equal")
    ax.set_xlabel("x / a")
    ax.set_ylabel("y / a")
    ax.set_title(title)
    out = a.out or os.path.join(a.run, "plots", f"streamlines_step_{step:06d}.png")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main(sys.argv[1:])
