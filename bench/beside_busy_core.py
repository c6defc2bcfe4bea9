#!/usr/bin/python3
"""capsflow run beside a busy core: steps/s on 1 and 2 threads, idle and with another
process spinning on one core, under capsflow's wait policy (passive unless the user sets
one) and under the spinning one (OMP_WAIT_POLICY=active, libgomp's default before).

What it measures is `capsflow run` itself (its progress line's steps/s, which leaves out the
set-up). Medians of --reps runs, alternated so that drifts of a shared machine hit every
variant alike. Usage:

  bench/beside_busy_core.py [--exe build/release/apps/capsflow/capsflow]
                            [--case examples/suspension_rbc30.toml] [--t-end 0.3125] [--reps 3]
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

RATE = re.compile(rb"([0-9.]+) steps/s")


def steps_per_second(exe, case, t_end, threads, env, out):
    shutil.rmtree(out, ignore_errors=True)
    args = [exe, "run"] + ([case] if case else []) + ["--out", out, "--threads", str(threads),
                                                       "--set", f"time.t_end={t_end}", "--no-plots"]
    p = subprocess.run(args, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, check=False)
    rates = RATE.findall(p.stdout)
    if p.returncode != 0 or not rates:
        sys.exit(f"beside_busy_core: {' '.join(args)} failed (exit {p.returncode}):\n{p.stdout.decode()[-2000:]}")
    return float(rates[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default="build/release/apps/capsflow/capsflow")
    ap.add_argument("--case", default="examples/suspension_rbc30.toml", help="config file; '' for the built-in case")
    ap.add_argument("--t-end", default="0.3125", help="shear-rate time to run (0.3125 = 20 steps of the 74-cell case)")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--also", action="append", default=[], metavar="VAR=VALUE",
                    help="another 2-thread variant with this environment variable, e.g. GOMP_SPINCOUNT=10000")
    a = ap.parse_args()

    base = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")}
    policies = {"capsflow default": base, "spinning (active)": dict(base, OMP_WAIT_POLICY="active")}
    for v in a.also:
        name, _, value = v.partition("=")
        policies[v] = dict(base, **{name: value})
    variants = [(1, "capsflow default")] + [(2, p) for p in policies]
    out = tempfile.mkdtemp(prefix="capsflow_busy_")
    results = {}
    for load in ("idle", "one core busy"):
        spinner = None
        if load != "idle":
            spinner = subprocess.Popen(["/bin/sh", "-c", "while :; do :; done"])
        try:
            for _ in range(a.reps):
                for threads, policy in variants:
                    r = steps_per_second(a.exe, a.case, a.t_end, threads, policies[policy], os.path.join(out, "run"))
                    results.setdefault((load, threads, policy), []).append(r)
        finally:
            if spinner:
                spinner.kill()
                spinner.wait()
    shutil.rmtree(out, ignore_errors=True)

    print(f"case {a.case or 'built-in'}, t_end {a.t_end}, {a.reps} runs each, {os.cpu_count()} processors")
    print(f"{'load':<15} {'threads':>7}  {'wait policy':<22} {'steps/s (median)':>16}  {'vs 1 thread':>11}  runs")
    for load in ("idle", "one core busy"):
        one = statistics.median(results[(load, 1, "capsflow default")])
        for threads, policy in variants:
            rs = results[(load, threads, policy)]
            m = statistics.median(rs)
            print(f"{load:<15} {threads:>7}  {policy:<22} {m:>16.2f}  {m / one:>10.2f}x  "
                  + " ".join(f"{r:.2f}" for r in rs))


if __name__ == "__main__":
    main()
