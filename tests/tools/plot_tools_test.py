#!/usr/bin/python3
"""ctest for the campaign plot tools on small synthetic tables: the tool
exits 0 and writes a non-empty PNG. Catches: a tool broken by a column name
change in sweep.csv / bifurcation.csv, or one that writes nothing.

Usage: plot_tools_test.py SOURCE_DIR phase_diagram|bifurcation
"""
import os
import subprocess
import sys
import tempfile

SWEEP = """case,capsule.0.G,capsule.0.viscosity_ratio,status,wall_seconds,regime,mean_theta,swing_amplitude,period,tank_treading_frequency,sequence,changed_at,D,theta,run_dir
a,0.05,0.5,finished,1.0,tumbling,,,20.0,,,,0.1,0.2,r/a
b,1.4,0.5,finished,1.0,swinging,0.3,0.05,10.0,0.4,,,0.2,0.3,r/b
c,0.2,2,finished,1.0,transient,0.2,0.04,18.0,0.3,swinging -> tumbling,12.5,0.2,0.3,r/c
d,1.4,7,finished,1.0,intermittent,0.2,0.1,15.0,0.1,swinging <-> tumbling,8.0,0.2,0.3,r/d
e,0.1,7,failed,1.0,,,,,,,,,,r/e
f,0.5,1,finished,1.0,undetermined,,,,,,,0.2,0.3,r/f
g,0.2,1,finished,1.0,swinging,0.2,0.1,11.0,0.3,tumbling -> swinging,10.9,0.2,0.3,r/g
"""

BIF = """Ly,G,y0c,low,high,evaluations,converged,message
10,0.2,0.35,0.3,0.4,9,true,"bracket [0.3, 0.4] within the tolerance 0.1"
20,0.2,0.15,0.1,0.2,9,true,ok
30,0.2,,0.05,1,2,false,"the lower end y0 = 0.05 gave crossing, not reversing: widen the bracket downwards"
10,0.5,0.25,0.2,0.3,9,true,ok
"""


def main(source, which):
    with tempfile.TemporaryDirectory() as d:
        table = os.path.join(d, "sweep.csv" if which == "phase_diagram" else "bifurcation.csv")
        with open(table, "w") as f:
            f.write(SWEEP if which == "phase_diagram" else BIF)
        png = os.path.join(d, "out.png")
        tool = os.path.join(source, "tools", f"plot_{which}.py")
        md = os.path.join(d, "table.md")
        args = ([sys.executable, tool, table, png, "--table", md] if which == "phase_diagram"
                else [sys.executable, tool, table, "-o", png])
        r = subprocess.run(args, capture_output=True, text=True)
        if r.returncode != 0:
            print(r.stdout, r.stderr)
            return 1
        if which == "phase_diagram":  # the Markdown grid: a header, a rule, one row per G
            with open(md) as f:
                lines = f.read().splitlines()
            if len(lines) != 2 + 5 or "tumbling -> swinging at 10.9" not in lines[4] or "failed" not in lines[3]:
                print("unexpected table:", *lines, sep="\n")
                return 1
        with open(png, "rb") as f:
            head = f.read(8)
        size = os.path.getsize(png)
        if head != b"\x89PNG\r\n\x1a\n" or size < 2000:
            print(f"{png}: not a PNG or too small ({size} bytes)")
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
