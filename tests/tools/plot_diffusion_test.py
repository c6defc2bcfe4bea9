#!/usr/bin/python3
"""ctest: `capsflow analyze` and tools/plot_diffusion.py on a synthetic run.

Catches: the analysis or the plot failing on a run directory, an empty or
missing PNG, and an exponent far from the synthetic random walk's alpha = 1.
Usage: plot_diffusion_test.py CAPSFLOW_EXE PLOT_SCRIPT
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np


def main(exe, plot):
    with tempfile.TemporaryDirectory() as run:
        with open(os.path.join(run, "config.toml"), "w") as f:
            f.write("[domain]\nsize = [8.0, 4.0, 8.0]\n")
        rng = np.random.default_rng(1)
        n, steps, dt, D = 40, 300, 0.5, 0.02
        x = np.zeros((n, 3))
        with open(os.path.join(run, "capsules.csv"), "w") as f:
            f.write("t,capsule,cx,cy,cz,D\n")
            for k in range(steps + 1):
                wrapped = x.copy()  # as if the code wrapped x and z into the box
                wrapped[:, 0] -= 8.0 * np.floor(wrapped[:, 0] / 8.0 + 0.5)
                wrapped[:, 2] -= 8.0 * np.floor(wrapped[:, 2] / 8.0 + 0.5)
                for c in range(n):
                    f.write(f"{k * dt!r},{c},{wrapped[c, 0]!r},{wrapped[c, 1]!r},{wrapped[c, 2]!r},0.0\n")
                x += rng.normal(0.0, np.sqrt(2 * D * dt), size=(n, 3))
        subprocess.run([exe, "analyze", run, "--reference-time", "10", "--window", "5", "140", "--bootstrap", "50"],
                       check=True)
        with open(os.path.join(run, "analysis", "diffusion.json")) as f:
            fit = json.load(f)
        for axis in "xyz":
            alpha = fit[f"alpha_{axis}"]["value"]
            if abs(alpha - 1.0) > 0.25:
                sys.exit(f"alpha_{axis} = {alpha}, expected about 1")
        subprocess.run(["/usr/bin/python3", plot, run], check=True)
        png = os.path.join(run, "plots", "diffusion.png")
        if not os.path.exists(png) or os.path.getsize(png) < 1000:
            sys.exit(f"{png} missing or empty")
    print("ok")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
