#!/usr/bin/python3
"""tools/plot_trajectories.py on synthetic two-capsule runs (one with x wrapped
across the periodic boundary and a summary.json): it must run, in both modes,
and write a non-empty PNG. Catches a tool that breaks on the run-directory
format (column names, config.toml, summary.json) or writes nothing."""
import json
import math
import os
import subprocess
import sys
import tempfile

tool = os.path.join(sys.argv[1], "tools", "plot_trajectories.py")
with tempfile.TemporaryDirectory() as tmp:
    runs = []
    for y0 in (0.2, 1.0):
        run = os.path.join(tmp, f"y{y0}")
        os.makedirs(run)
        with open(os.path.join(run, "config.toml"), "w") as f:
            f.write("[domain]\nsize = [20.0, 10.0, 10.0]\n")
        with open(os.path.join(run, "capsules.csv"), "w") as f:
            f.write("t,capsule,cx,cy,cz,D\n")
            for i in range(60):
                t = 0.5 * i
                x = -5 + 0.5 * t
                x = x - 20 * math.floor((x + 10) / 20)  # wrapped into [-10, 10)
                y = y0 + 0.1 * math.tanh(t - 10)
                f.write(f"{t},0,{x},{y},0,0.1\n{t},1,{-x},{-y},0,0.1\n")
        with open(os.path.join(run, "summary.json"), "w") as f:
            json.dump({"pair": {"outcome": "crossing"}}, f)
        runs.append(run)
    # --relative to a named file; the default mode into the first run's plots/.
    out = os.path.join(tmp, "t.png")
    subprocess.run(["/usr/bin/python3", tool, "-o", out, "--relative", *runs], check=True)
    subprocess.run(["/usr/bin/python3", tool, *runs], check=True)
    for png in (out, os.path.join(runs[0], "plots", "trajectories.png")):
        with open(png, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n", png + " is not a PNG"
        assert os.path.getsize(png) > 1000, png + " is too small"
print("ok")
