#!/usr/bin/python3
"""tools/ib_order_report.py on synthetic runs D = D0 + c h^p: it must read off the order p and
D0 (exact data: to 1e-6), report the deviation at 64^3 against full's limit, draw a PNG, fall back
to p = 2 for non-monotone data, and refuse a directory without runs. Catches a fit through the
wrong points, a deviation against another correction's limit, and a tool that writes nothing."""
import os
import subprocess
import sys
import tempfile

tool = os.path.join(sys.argv[1], "tools", "ib_order_report.py")
with tempfile.TemporaryDirectory() as tmp:
    cases = {"full": (0.156, 0.3, 2.0), "none": (0.156, 0.12, 1.0)}
    for corr, (d0, c, p) in cases.items():
        for n in (32, 48, 64, 96):
            run = os.path.join(tmp, f"ib_{corr}_G0.025_{n}")
            os.makedirs(run)
            with open(os.path.join(run, "capsules.csv"), "w") as f:
                f.write("t,capsule,D\n")
                for i in range(13):
                    f.write(f"{0.5 * i},0,{d0 + c * (10.0 / n) ** p}\n")
    # Non-monotone differences: no order, Richardson with p = 2.
    for n, d in ((32, 0.30), (48, 0.28), (64, 0.281), (96, 0.2805)):
        run = os.path.join(tmp, f"ib_smoothing_G0.05_{n}")
        os.makedirs(run)
        with open(os.path.join(run, "capsules.csv"), "w") as f:
            f.write("t,capsule,D\n" + "".join(f"{0.5 * i},0,{d}\n" for i in range(13)))
    fig = os.path.join(tmp, "fig.png")
    r = subprocess.run(["/usr/bin/python3", tool, tmp, "--figure", fig], capture_output=True, text=True, check=True)
    lines = {l.split("|")[2].strip() + l.split("|")[1].strip(): l for l in r.stdout.splitlines() if l.startswith("| 0.0")}
    full = lines["full0.025"].split("|")
    assert full[7].strip() == "2.0" and full[8].strip() == "0.1560", r.stdout
    none = lines["none0.025"].split("|")
    assert none[7].strip() == "1.0" and none[8].strip() == "0.1560", r.stdout
    # none at 64^3: (0.156 + 0.12 * 0.15625) / 0.156 - 1 = +12.0 %, against its own and full's limit.
    assert none[9].strip() == "+12.0 %" and none[10].strip() == "+12.0 %", r.stdout
    smooth = lines["smoothing0.05"].split("|")
    assert smooth[7].strip() == "–" and abs(float(smooth[8]) - (0.2805 - 0.0005 / (1.5**2 - 1))) < 1e-4, r.stdout
    with open(fig, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    empty = os.path.join(tmp, "empty")
    os.makedirs(empty)
    r = subprocess.run(["/usr/bin/python3", tool, empty], capture_output=True, text=True)
    assert r.returncode != 0 and "no ib_" in r.stderr, r.stderr
print("ok")
