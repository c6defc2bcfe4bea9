#!/usr/bin/python3
"""Snapshot of a suspension coloured by a membrane field, like Le & Tan 2014 Fig. 21.

Usage:
  /usr/bin/python3 tools/plot_suspension.py RUN [--step N] [--color mean_curvature force_magnitude ...]
      [--out PNG]

Reads RUN/capsules/step_NNNNNN.h5 (default: the last snapshot written) and
RUN/config.toml (the box). Each capsule is moved by whole periods in x and z so
that its centroid lies in the box (capsflow never wraps markers: in a long run
cells are many periods away), then drawn as its control mesh without edges,
each triangle coloured by the mean of a per-vertex field over its corners, one
panel per field. Colour limits are the 2nd and 98th percentiles over all cells
(a few degraded elements would otherwise set the scale). The view is from
above the upper wall at an angle, flow along x, walls normal to y, box drawn in
outline with its true proportions. Output: --out, default
RUN/plots/suspension_step_N.png. Uses Debian's numpy, matplotlib, h5py.
"""
import argparse
import os
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_shapes import read_capsules, snapshots  # noqa: E402

LABELS = {"mean_curvature": "mean curvature H [1/a]", "force_magnitude": "|F| [mu shear rate a^2]"}


def box_of(run):
    with open(os.path.join(run, "config.toml"), "rb") as f:
        return tomllib.load(f)["domain"]["size"]


def wrapped(points, box):
    """The capsule moved by whole periods in x and z so that its centroid is in the box."""
    c = points.mean(axis=0)
    shift = np.zeros(3)
    for d in (0, 2):
        shift[d] = -box[d] * np.floor((c[d] + 0.5 * box[d]) / box[d])
    return points + shift


def draw_box(ax, box):
    hx, hy, hz = (0.5 * b for b in box)
    for y in (-hy, hy):
        xs = [-hx, hx, hx, -hx, -hx]
        zs = [-hz, -hz, hz, hz, -hz]
        ax.plot(xs, zs, [y] * 5, color="0.5", lw=0.6)
    for x in (-hx, hx):
        for z in (-hz, hz):
            ax.plot([x, x], [z, z], [-hy, hy], color="0.5", lw=0.6)


def panel(fig, pos, caps, field, box, t):
    ax = fig.add_subplot(1, 2, pos, projection="3d")
    values = np.concatenate([v for (_, _, _, v) in caps])
    lo, hi = np.percentile(values, [2, 98])
    cmap = plt.get_cmap("viridis")
    norm = matplotlib.colors.Normalize(vmin=lo, vmax=hi)
    for _, pts, tri, v in caps:
        p = wrapped(pts, box)
        # Plot axes (x, z, y): the walls (normal to y) are horizontal in the picture.
        verts = p[tri][:, :, [0, 2, 1]]
        col = Poly3DCollection(verts, facecolors=cmap(norm(v[tri].mean(axis=1))), edgecolors="none")
        ax.add_collection3d(col)
    draw_box(ax, box)
    ax.set_xlim(-box[0] / 2, box[0] / 2)
    ax.set_ylim(-box[2] / 2, box[2] / 2)
    ax.set_zlim(-box[1] / 2, box[1] / 2)
    ax.set_box_aspect((box[0], box[2], box[1]))
    ax.set_xlabel("x / a (flow)")
    ax.set_ylabel("z / a (vorticity)")
    ax.set_zlabel("y / a")
    ax.set_zticks([-box[1] / 2, 0, box[1] / 2])
    ax.view_init(elev=35, azim=-60)
    ax.set_title(f"{LABELS.get(field, field)}, $\\dot\\gamma t$ = {t:.4g}")
    fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, shrink=0.5, pad=0.1)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--step", type=int, help="snapshot step (default: the last one)")
    ap.add_argument("--color", nargs="+", default=["mean_curvature", "force_magnitude"],
                    help="per-vertex fields, one panel each (at most 2)")
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    snaps = snapshots(a.run)
    if not snaps:
        raise SystemExit(f"{a.run}: no membrane snapshots in capsules/ (output.membranes_every = 0?)")
    step = a.step if a.step is not None else list(snaps)[-1]
    if step not in snaps:
        raise SystemExit(f"{a.run}: no snapshot at step {step} (have {', '.join(map(str, snaps))})")
    if not 1 <= len(a.color) <= 2:
        raise SystemExit("--color takes one or two fields")
    box = box_of(a.run)
    fig = plt.figure(figsize=(7.5 * len(a.color), 5.5))
    for k, field in enumerate(a.color):
        t, caps = read_capsules(snaps[step], field)
        panel(fig, k + 1, caps, field, box, t)
    fig.tight_layout()
    out = a.out or os.path.join(a.run, "plots", f"suspension_step_{step}.png")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main(sys.argv[1:])
