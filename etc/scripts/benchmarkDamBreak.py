#!/usr/bin/env python3
"""Dam-break benchmark: run time against accuracy for each correction.

    benchmarkDamBreak.py [--build build] [--dx 0.02 0.01 0.005] [--threads 1 2]
                         [--corrections none cspm fpm kgf] [--endTime 0.05] [--front]
                         [--out benchmarks/damBreak.csv]

Runs tutorials/damBreakFoam/damBreak2D (in a scratch copy) for every combination and writes one
CSV row each: dx, threads, correction, particles (fluid + wall), steps, seconds,
particleStepsPerSecond, interactionsPerSecond (both from the solver's own "End:" line, which
times the time loop only), and, with --front, the mean relative front error against Martin &
Moyce (etc/scripts/frontError.py; the run then goes to t = 0.6 s, T = 3.8, whatever --endTime
says). Also prints the cost of each correction relative to none. Standard library only.
"""
import argparse
import csv
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))


def run(cmd, env, cwd):
    p = subprocess.run(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return p.returncode, p.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--dx", nargs="+", default=["0.02", "0.01", "0.005"])
    ap.add_argument("--threads", nargs="+", default=["1", "2"])
    ap.add_argument("--corrections", nargs="+", default=["none", "cspm", "fpm", "kgf"])
    ap.add_argument("--endTime", default="0.05")
    ap.add_argument("--front", action="store_true")
    ap.add_argument("--out", default=os.path.join(ROOT, "benchmarks", "damBreak.csv"))
    a = ap.parse_args()
    bindir = os.path.join(os.path.abspath(a.build), "bin")
    end = "0.6" if a.front else a.endTime
    rows = []
    work = tempfile.mkdtemp(prefix="sphDamBreakBench")
    try:
        for dx in a.dx:
            for corr in a.corrections:
                for threads in a.threads:
                    case = os.path.join(work, f"dx{dx}_{corr}_{threads}")
                    shutil.copytree(os.path.join(ROOT, "tutorials", "damBreakFoam", "damBreak2D"), case)
                    env = dict(os.environ, OMP_NUM_THREADS=threads)
                    # The whole correction dictionary: plain SPH has no maxConditionNumber.
                    cdict = "{ type none; }" if corr == "none" else "{ type %s; maxConditionNumber 20; }" % corr
                    sets = ["-set", f"system/particleDict:dx={dx}", "-set", f"system/controlDict:endTime={end}",
                            "-set", f"system/sphSchemes:correction={cdict}"]
                    rc, out = run([os.path.join(bindir, "generateParticles")] + sets, env, case)
                    if rc != 0:
                        sys.exit(out)
                    rc, out = run([os.path.join(bindir, "damBreakFoam")] + sets, env, case)
                    m = re.search(r"End: (\d+) steps in .*?: ([0-9.e+]+) particle-steps/s, ([0-9.e+]+) interactions/s", out)
                    n = re.search(r"(\d+) fluid \+ (\d+) wall particles", out)
                    row = {"dx": dx, "threads": threads, "correction": corr,
                           "particles": int(n.group(1)) + int(n.group(2)) if n else "",
                           "steps": m.group(1) if m else "", "particleStepsPerSecond": m.group(2) if m else "",
                           "interactionsPerSecond": m.group(3) if m else "",
                           "outcome": "ok" if rc == 0 else "stopped: " + out.strip().splitlines()[-1][:120]}
                    if m:
                        row["seconds"] = f"{float(row['particles']) * int(m.group(1)) / float(m.group(2)):.3f}"
                    if a.front and rc == 0:
                        rc2, fout = run([sys.executable, os.path.join(HERE, "frontError.py"),
                                         os.path.join(case, "postProcessing", "surgeFront", "0", "surgeFront.dat")], env, case)
                        f = re.search(r"T in \[.*\]: ([0-9.]+)%", fout)
                        row["frontError"] = f.group(1) if f else ""
                    rows.append(row)
                    print(", ".join(f"{k} {v}" for k, v in row.items()), flush=True)
                    shutil.rmtree(case)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    fields = ["dx", "threads", "correction", "particles", "steps", "seconds", "particleStepsPerSecond",
              "interactionsPerSecond", "frontError", "outcome"]
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in fields})
    # Cost relative to none, per dx and thread count.
    base = {(r["dx"], r["threads"]): float(r["particleStepsPerSecond"]) for r in rows
            if r["correction"] == "none" and r["particleStepsPerSecond"]}
    for r in rows:
        b = base.get((r["dx"], r["threads"]))
        if b and r["particleStepsPerSecond"]:
            print(f"dx {r['dx']} threads {r['threads']} {r['correction']}: cost {b / float(r['particleStepsPerSecond']):.2f} x none")
    print("wrote", a.out)


if __name__ == "__main__":
    main()
