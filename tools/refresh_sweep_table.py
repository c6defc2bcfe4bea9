#!/usr/bin/python3
"""Rewrite a sweep table from its cases' summary.json files (after some cases were extended with
`capsflow resume RUN --set time.t_end=...`, which `capsflow sweep` would treat as other cases).

Usage: /usr/bin/python3 tools/refresh_sweep_table.py ROOT/sweep.csv OUT.csv
Keeps the parameter columns and the case order; refreshes status, the motion fields of capsule 0,
the last D and theta, and adds t_end (the time the case reached).
"""
import csv
import json
import os
import sys


def main(src, out):
    with open(src) as f:
        rows = list(csv.DictReader(f))
    fields = list(rows[0].keys()) + ["t_end"]
    root = os.path.dirname(os.path.abspath(src))
    for r in rows:
        run = r["run_dir"] if os.path.isabs(r["run_dir"]) else os.path.join(root, os.path.basename(r["run_dir"]))
        try:
            with open(os.path.join(run, "summary.json")) as f:
                s = json.load(f)
        except (OSError, ValueError):
            r["t_end"] = ""
            continue
        r["status"] = s.get("status", "")
        r["t_end"] = s.get("t", "")
        caps = s.get("capsules")
        if isinstance(caps, list) and caps:
            c = caps[0]
            m = c.get("motion", {})
            for k in ("regime", "mean_theta", "swing_amplitude", "period", "tank_treading_frequency",
                      "sequence", "changed_at"):
                if k not in fields:  # a table from before the column existed
                    continue
                v = m.get(k)
                r[k] = "" if v is None else v
            r["D"], r["theta"] = c.get("D", ""), c.get("theta", "")
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
