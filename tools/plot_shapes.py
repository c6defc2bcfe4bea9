#!/usr/bin/python3
"""Capsule snapshots from the membrane series (RUN/capsules/step_NNNNNN.h5).

Usage:
  /usr/bin/python3 tools/plot_shapes.py RUN [--step N ...] [--color mean_curvature|force_magnitude|...]
      [--refined] [--out PNG]

One row per snapshot (default: the first and the last one written): left, a
3-D view of every capsule's control mesh with each triangle coloured by the
mean of a per-vertex field over its corners (mean curvature H [1/a], 1 on the
unit sphere, or the nodal force magnitude [mu shear rate a^2]; any
per-vertex dataset of the file works), like the paper's Figs. 18 and 21;
right, the outline of each capsule's cross-section with the shear plane
through its centroid, z = z_c (flow along x, walls normal to y). --refined
draws the limit surfaces sampled on the refined meshes instead (written with
output.membranes_refine = 1 or 2; they carry the curvature, not the forces).
Output: --out, default RUN/plots/shapes.png. Uses Debian's numpy, matplotlib
and h5py (Agg backend).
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
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402,F401


def snapshots(run):
    files = glob.glob(os.path.join(run, "capsules", "step_*.h5"))
    steps = {}
    for f in files:
        m = re.fullmatch(r"step_(\d+)\.h5", os.path.basename(f))
        if m:
            steps[int(m.group(1))] = f
    return dict(sorted(steps.items()))


def capsule_groups(h5, refined):
    """Names of the capsule groups: capsule_<i>, or capsule_<i>_refined (output.membranes_refine > 0)."""
    pattern = r"capsule_\d+_refined" if refined else r"capsule_\d+"
    return sorted(k for k in h5.keys() if re.fullmatch(pattern, k))


def read_capsules(path, field, refined=False):
    out = []
    with h5py.File(path, "r") as h5:
        t = float(h5.attrs.get("time", np.nan))
        names = capsule_groups(h5, refined)
        if not names:
            raise SystemExit(f"{path}: no {'refined ' if refined else ''}capsule groups (output.membranes_refine = 0?)")
        for name in names:
            g = h5[name]
            if field not in g:
                raise SystemExit(f"{path}: no per-vertex field '{field}' (have: {', '.join(g.keys())})")
            out.append((name, g["points"][()], g["triangles"][()].astype(int), g[field][()]))
    return t, out


def section(points, triangles, z0):
    """Segments where the plane z = z0 cuts the triangles: an (n, 2, 2) array of (x, y) ends."""
    segments = []
    d = points[:, 2] - z0
    for tri in triangles:
        ends = []
        for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            if (d[a] < 0) != (d[b] < 0):
                s = d[a] / (d[a] - d[b])
                p = points[a] + s * (points[b] - points[a])
                ends.append(p[:2])
        if len(ends) == 2:
            segments.append(ends)
    return np.array(segments).reshape(-1, 2, 2)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run")
    p.add_argument("--step", type=int, action="append", help="snapshot step (repeatable; default first and last)")
    p.add_argument("--color", default="mean_curvature", help="per-vertex field to colour by")
    p.add_argument("--refined", action="store_true",
                   help="draw the refined limit surfaces (capsule_<i>_refined, output.membranes_refine > 0)")
    p.add_argument("--out", help="PNG to write (default RUN/plots/shapes.png)")
    a = p.parse_args(argv)

    available = snapshots(a.run)
    if not available:
        raise SystemExit(f"no membrane snapshots in {a.run}/capsules (output.membranes_every = 0?)")
    steps = a.step or sorted({min(available), max(available)})
    missing = [s for s in steps if s not in available]
    if missing:
        raise SystemExit(f"no snapshot of step(s) {missing}; there are {list(available)}")
    data = [read_capsules(available[s], a.color, a.refined) for s in steps]
    values = np.concatenate([c[3] for _, caps in data for c in caps])
    norm = plt.Normalize(np.min(values), np.max(values) if np.max(values) > np.min(values) else np.min(values) + 1)
    cmap = plt.get_cmap("viridis")

    fig = plt.figure(figsize=(11, 4.5 * len(steps)))
    for row, (step, (t, caps)) in enumerate(zip(steps, data)):
        ax3 = fig.add_subplot(len(steps), 2, 2 * row + 1, projection="3d")
        ax2 = fig.add_subplot(len(steps), 2, 2 * row + 2)
        lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
        for name, pts, tri, v in caps:
            face_values = v[tri].mean(axis=1)
            poly = Poly3DCollection(pts[tri], facecolors=cmap(norm(face_values)), edgecolors="k", linewidths=0.1)
            ax3.add_collection3d(poly)
            lo, hi = np.minimum(lo, pts.min(axis=0)), np.maximum(hi, pts.max(axis=0))
            z_c = pts[:, 2].mean()
            seg = section(pts, tri, z_c)
            ax2.add_collection(LineCollection(seg, colors="k", linewidths=1.2))
            ax2.plot(*pts[:, :2].mean(axis=0), "+", color="C3")
        centre, half = 0.5 * (lo + hi), 0.5 * np.max(hi - lo) * 1.05
        for setter, c in zip((ax3.set_xlim, ax3.set_ylim, ax3.set_zlim), centre):
            setter(c - half, c + half)
        ax3.set_box_aspect((1, 1, 1))
        ax3.view_init(elev=25, azim=-60)
        ax3.set_xlabel("x / a")
        ax3.set_ylabel("y / a")
        ax3.set_zlabel("z / a")
        ax3.set_title(f"step {step}, $\\dot\\gamma t$ = {t:.4g}")
        ax2.set_xlim(centre[0] - half, centre[0] + half)
        ax2.set_ylim(centre[1] - half, centre[1] + half)
        ax2.set_aspect("equal")
        ax2.set_xlabel("x / a")
        ax2.set_ylabel("y / a")
        ax2.set_title("cross-section z = $z_c$")
        ax2.grid(alpha=0.3)
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=fig.axes, shrink=0.6, label=a.color.replace("_", " "))
    out = a.out or os.path.join(a.run, "plots", "shapes.png")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main(sys.argv[1:])
