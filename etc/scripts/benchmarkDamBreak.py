#!/usr/bin/env python3
"""Dam-break benchmark: run time against accuracy for each correction.

    benchmarkDamBreak.py [--build build] [--dx 0.02 0.01 0.005] [--threads 1 2]
                         [--corrections none cspm fpm kgf] [--start 0.3] [--window 0.02]
                         [--frontThreads 2] [--repeat 3] [--noFront] [--out benchmarks/damBreak.csv]

For every dx and correction, tutorials/damBreakFoam/damBreak2D runs (in a scratch copy) to
t = 0.6 s (T = 3.8) on --frontThreads threads; its surge front gives the mean relative error
against Martin & Moyce (etc/scripts/frontError.py, T in [0.4, 3.3]), and its own "End:" line the
speed of the whole run. Then, for each thread count, the run restarts from the time directory
--start (0.3 s: the surge is at full speed, neighbour lists are rebuilt every few steps) for
--window seconds of simulated time, and the solver's "End:" line (the time loop only) gives
particle-steps and interactions per second. One CSV row per (dx, correction, threads): dx, threads,
correction, particles (fluid + wall), steps, seconds, particleStepsPerSecond,
interactionsPerSecond, costVsNone (time per step relative to none at the same dx and threads),
frontError, wholeRunParticleStepsPerSecond, outcome. Each speed run is repeated --repeat times (the
thread counts in turn) and the fastest kept (on a shared virtual machine the spread is +-25%; the fastest is the least
disturbed); medianParticleStepsPerSecond gives the median. --noFront stops the first run at
--start instead (no front error, faster). Standard library only.

Thread scaling: speedUp is the fastest run on N threads over the fastest on 1, medianSpeedUp the
median over the repeats of (N threads / 1 thread) within one repeat. Before and after each
repeat, sphThreadCapacity (test/benchmark/threadCapacity.cpp; in the build's bin/ when it was
built) measures what the machine itself gives N threads over one on work with nothing shared;
machineCapacity is its median over the configuration's repeats and minMachineCapacity the
lowest. On this project's 2-core virtual machine it drops to 1.3-1.6 for minutes when the host
shares the cores: a speed-up measured then says that, not what the solver can do.
"""
import argparse
import csv
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
END = re.compile(r"End: (\d+) steps in .*?: ([0-9.e+]+) particle-steps/s, ([0-9.e+]+) interactions/s")
SIZE = re.compile(r"(\d+) fluid \+ (\d+) wall particles")


def run(cmd, threads, cwd):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    p = subprocess.run(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return p.returncode, p.stdout


def capacity(bindir, threads):
    """sphThreadCapacity's figure for `threads` threads, or None if it is not built."""
    exe = os.path.join(bindir, "sphThreadCapacity")
    if not os.path.exists(exe) or int(threads) < 2:
        return None
    p = subprocess.run([exe, "--threads", str(threads), "--seconds", "0.2"], stdout=subprocess.PIPE, text=True)
    m = re.match(r"capacity ([0-9.]+)", p.stdout)
    return float(m.group(1)) if m else None


def settings(dx, corr):
    # The whole correction dictionary: plain SPH has no maxConditionNumber.
    cdict = "{ type none; }" if corr == "none" else "{ type %s; maxConditionNumber 20; }" % corr
    return ["-set", f"system/particleDict:dx={dx}", "-set", f"system/sphSchemes:correction={cdict}"]


def speed(out):
    m, n = END.search(out), SIZE.search(out)
    if not (m and n):
        return {}
    particles = int(n.group(1)) + int(n.group(2))
    steps, pss = int(m.group(1)), float(m.group(2))
    return {"particles": particles, "steps": steps, "particleStepsPerSecond": m.group(2),
            "interactionsPerSecond": m.group(3), "seconds": f"{particles * steps / pss:.3f}"}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--dx", nargs="+", default=["0.02", "0.01", "0.005"])
    ap.add_argument("--threads", nargs="+", default=["1", "2"])
    ap.add_argument("--corrections", nargs="+", default=["none", "cspm", "fpm", "kgf"])
    ap.add_argument("--start", default="0.3")
    ap.add_argument("--window", default="0.02")
    ap.add_argument("--frontThreads", default="2")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--noFront", action="store_true")
    ap.add_argument("--out", default=os.path.join(ROOT, "benchmarks", "damBreak.csv"))
    a = ap.parse_args()
    bindir = os.path.join(os.path.abspath(a.build), "bin")
    rows = []
    work = tempfile.mkdtemp(prefix="sphDamBreakBench")
    try:
        for dx in a.dx:
            for corr in a.corrections:
                case = os.path.join(work, f"dx{dx}_{corr}")
                shutil.copytree(os.path.join(ROOT, "tutorials", "damBreakFoam", "damBreak2D"), case,
                                ignore=shutil.ignore_patterns("[0-9]*", "postProcessing", "*.pvd", "log.*"))
                sets = settings(dx, corr)
                rc, out = run([os.path.join(bindir, "generateParticles")] + sets, 1, case)
                if rc != 0:
                    sys.exit(out)
                # The accuracy run, 0 -> 0.6 s (or only to the start of the speed runs).
                first = a.start if a.noFront else "0.6"
                rc, out = run([os.path.join(bindir, "damBreakFoam")] + sets + ["-set", f"system/controlDict:endTime={first}"],
                              a.frontThreads, case)
                front, whole = "", speed(out).get("particleStepsPerSecond", "")
                outcome = "ok" if rc == 0 else "stopped: " + out.strip().splitlines()[-1][:120]
                if rc == 0 and not a.noFront:
                    _, fout = run([sys.executable, os.path.join(HERE, "frontError.py"),
                                   os.path.join(case, "postProcessing", "surgeFront", "0", "surgeFront.dat")], 1, case)
                    f = re.search(r"T in \[.*\]: ([0-9.]+)%", fout)
                    front = f.group(1) if f else ""
                # The speed runs: restart at --start for --window seconds, one output at the end.
                # The thread counts take turns within each repeat, so that a slow spell of the
                # machine hits them alike instead of all repeats of one of them.
                end = f"{float(a.start) + float(a.window):.6g}"
                samples = {threads: [] for threads in a.threads}
                ratios = {threads: [] for threads in a.threads}
                probes = []
                most = max(a.threads, key=int)
                failed = {}
                for _ in range(a.repeat if rc == 0 else 0):
                    probes.append(capacity(bindir, most))
                    this = {}
                    for threads in a.threads:
                        if threads in failed:
                            continue
                        rc2, out2 = run([os.path.join(bindir, "damBreakFoam")] + sets
                                        + ["-set", f"system/controlDict:startTime={a.start}",
                                           "-set", f"system/controlDict:endTime={end}",
                                           "-set", f"system/controlDict:writeInterval={a.window}"], threads, case)
                        if rc2 != 0:
                            failed[threads] = "speed run stopped: " + out2.strip().splitlines()[-1][:120]
                            continue
                        samples[threads].append(speed(out2))
                        this[threads] = float(samples[threads][-1]["particleStepsPerSecond"])
                        for d in os.listdir(case):  # keep the start directory for the next run
                            if re.fullmatch(r"[0-9.e+-]+", d) and abs(float(d) - float(end)) < 1e-9:
                                shutil.rmtree(os.path.join(case, d))
                    for threads in a.threads:
                        if threads in this and "1" in this:
                            ratios[threads].append(this[threads] / this["1"])
                    probes.append(capacity(bindir, most))
                probes = [c for c in probes if c is not None]
                for threads in a.threads:
                    row = {"dx": dx, "threads": threads, "correction": corr, "frontError": front,
                           "wholeRunParticleStepsPerSecond": whole if threads == a.frontThreads else "",
                           "outcome": failed.get(threads, outcome)}
                    got = sorted(samples[threads], key=lambda x: float(x["particleStepsPerSecond"]))
                    if got:
                        row.update(got[-1])
                        row["medianParticleStepsPerSecond"] = got[len(got) // 2]["particleStepsPerSecond"]
                    one = sorted(samples.get("1", []), key=lambda x: float(x["particleStepsPerSecond"]))
                    if got and one and threads != "1":
                        row["speedUp"] = f"{float(got[-1]['particleStepsPerSecond']) / float(one[-1]['particleStepsPerSecond']):.2f}"
                        if ratios[threads]:
                            row["medianSpeedUp"] = f"{statistics.median(ratios[threads]):.2f}"
                        if probes:
                            row["machineCapacity"] = f"{statistics.median(probes):.2f}"
                            row["minMachineCapacity"] = f"{min(probes):.2f}"
                    rows.append(row)
                    print(", ".join(f"{k} {v}" for k, v in row.items()), flush=True)
                shutil.rmtree(case)
    finally:
        shutil.rmtree(work, ignore_errors=True)

    # Cost relative to none (time per particle-step), per dx and thread count.
    base = {(r["dx"], r["threads"]): float(r["particleStepsPerSecond"]) for r in rows
            if r["correction"] == "none" and r.get("particleStepsPerSecond")}
    for r in rows:
        b = base.get((r["dx"], r["threads"]))
        if b and r.get("particleStepsPerSecond"):
            r["costVsNone"] = f"{b / float(r['particleStepsPerSecond']):.2f}"
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    fields = ["dx", "threads", "correction", "particles", "steps", "seconds", "particleStepsPerSecond",
              "medianParticleStepsPerSecond", "interactionsPerSecond", "costVsNone", "speedUp", "medianSpeedUp",
              "machineCapacity", "minMachineCapacity", "frontError", "wholeRunParticleStepsPerSecond", "outcome"]
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in fields})
    print("wrote", a.out)


if __name__ == "__main__":
    main()
