#!/usr/bin/python3
"""D(t) and theta(t) of every capsule of one or more runs: RUN/plots/deformation.png.

Usage: /usr/bin/python3 tools/plot_capsules.py RUN_DIR [RUN_DIR ...]
Kept for `make demo` and old scripts: the same picture as plot_timeseries.py
(which has the options: labels, one capsule, literature points, output name).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_timeseries  # noqa: E402

if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    plot_timeseries.main(sys.argv[1:] + ["--out", os.path.join(sys.argv[1], "plots", "deformation.png")])
