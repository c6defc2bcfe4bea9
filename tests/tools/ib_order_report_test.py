#!/usr/bin/python3
"""tools/ib_order_report.py on synthetic runs D = D0 + c h^p: it must read off the order p and
D0, report the deviation at 64^3 against the correction's own limit and against full's, use only
the rows in the window, report the volume leak (A/V) d(volume_shift)/dt, draw a PNG, fall back to
p = 2 for non-monotone data, and refuse a directory without runs. Catches a fit through the wrong
points, a deviation against the wrong limit, a window that is not applied, a leak rate with the
wrong factor, and a tool that writes nothing."""
import os
import subprocess
import sys
import tempfile

tool = os.path.join(sys.argv[1], "tools", "ib_order_report.py")


def write_run(root, name, d_in_window, leak=None):
    run = os.path.join(root, name)
    os.makedirs(run)
    with open(os.path.join(run, "capsules.csv"), "w") as f:
        f.write("t,capsule,D,volume,area,volume_shift\n")
        for i in range(17):
            t = 0.5 * i
            d = d_in_window if 4.0 <= t <= 6.0 else 9.0  # outside the default window: nonsense
            shift = (leak or 0.0) * t * 4.0 / 12.0  # A / V = 12 / 4 = 3 below
            f.write(f"{t},0,{d},4.0,12.0,{shift}\n")


with tempfile.TemporaryDirectory() as tmp:
    cases = {"full": (0.156, 0.3, 2.0), "none": (0.150, 0.12, 1.0)}
    for corr, (d0, c, p) in cases.items():
        for n in (32, 48, 64, 96):
            write_run(tmp, f"ib_{corr}_G0.025_{n}", d0 + c * (10.0 / n) ** p, leak=2e-4 if corr == "none" else None)
    # Non-monotone differences: no order, Richardson with p = 2.
    for n, d in ((32, 0.30), (48, 0.28), (64, 0.281), (96, 0.2805)):
        write_run(tmp, f"ib_smoothing_G0.05_{n}", d)
    fig = os.path.join(tmp, "fig.png")
    r = subprocess.run(["/usr/bin/python3", tool, tmp, "--figure", fig], capture_output=True, text=True, check=True)
    rows = {l.split("|")[2].strip() + l.split("|")[1].strip(): l.split("|") for l in r.stdout.splitlines()
            if l.startswith("| 0.0") and l.count("|") > 8}
    full, none, smooth = rows["full0.025"], rows["none0.025"], rows["smoothing0.05"]
    assert full[7].strip() == "2.0" and full[8].strip() == "0.1560", r.stdout
    assert none[7].strip() == "1.0" and none[8].strip() == "0.1500", r.stdout
    # none at 64^3: 0.150 + 0.12 * 0.15625 = 0.16875: +12.5 % over its own limit, +8.2 % over full's.
    assert none[9].strip() == "+12.5 %" and none[10].strip() == "+8.2 %", r.stdout
    assert smooth[7].strip() == "–" and abs(float(smooth[8]) - (0.2805 - 0.0005 / (1.5**2 - 1))) < 1e-4, r.stdout
    # The leak table: (A/V) d(volume_shift)/dt = 3 * (2e-4 / 3) = 2e-4 for none, 0 for full.
    leak_rows = [l for l in r.stdout.splitlines() if l.startswith("| 0.025 | none |") and l.count("|") < 9]
    assert leak_rows and leak_rows[0].count("2.0e-04") == 4, r.stdout
    with open(fig, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    # Another window sees the nonsense rows.
    r = subprocess.run(["/usr/bin/python3", tool, tmp, "--window", "6.5", "8"], capture_output=True, text=True, check=True)
    assert "| 0.025 | full | 9.0000 | 9.0000 |" in r.stdout, r.stdout
    empty = os.path.join(tmp, "empty")
    os.makedirs(empty)
    r = subprocess.run(["/usr/bin/python3", tool, empty], capture_output=True, text=True)
    assert r.returncode != 0 and "no ib_" in r.stderr, r.stderr
print("ok")
