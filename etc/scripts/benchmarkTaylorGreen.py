#!/usr/bin/env python3
"""Work-precision of every scheme on the Taylor-Green vortex (tutorials/wcsphFoam/taylorGreen2D).

    benchmarkTaylorGreen.py [--n 25 50 100] [--corrections none cspm kernelGradientCorrection fpm kgf]
                            [--forms nonConservative adjoint reverse] [--shifting none deltaPlus]
                            [--viscosity corrected plain]
                            [--c0 10] [--endTime 1] [--threads 2] [--jobs 1]
                            [--out benchmarks/taylorGreen.csv] [--build build]

For each n (dx = 1/n) x correction x correctedForm x shifting, runs the tutorial in a scratch
folder with correctedTerms (pressureGradient divergence densityGradient) for the matrix corrections
(plain SPH: densityGradient only, and no form), with the laminar term renormalised (`viscosity` in
correctedTerms, --viscosity corrected) or Morris's plain term (--viscosity plain), and records, at endTime, the taylorGreenError
function object's L2 velocity error and kinetic-energy error, the error of the maximum speed, the
wall time, the steps and the particle-steps per second, and whether a guard stopped the run.
Runs append to --out as they finish (a killed survey keeps what it measured); --report prints the
observed orders log2(e(n/2) / e(n)) per scheme between successive resolutions.
"""
import argparse
import csv
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

here = os.path.dirname(os.path.abspath(__file__))
project = os.path.abspath(os.path.join(here, "..", ".."))
tutorial = os.path.join(project, "tutorials", "wcsphFoam", "taylorGreen2D")
fields = ["correction", "form", "shifting", "viscosity", "n", "dx", "c0", "hOverDx", "endTime", "threads", "reached",
          "guard", "L2", "energyError", "maxSpeedError", "wallTime", "steps", "particleStepsPerSecond"]


def run(bindir, scratch, corr, form, shifting, viscosity, n, c0, hOverDx, end, threads):
    case = os.path.join(scratch, "%s-%s-%s-%s-%d-%g" % (corr, form, shifting, viscosity, n, c0))
    shutil.rmtree(case, ignore_errors=True)
    shutil.copytree(tutorial, case, ignore=shutil.ignore_patterns("[0-9]*", "postProcessing", "log.*", "*.pvd"))
    terms = "densityGradient" if corr == "none" else "pressureGradient divergence densityGradient"
    terms = "(" + terms + (" viscosity" if viscosity == "corrected" else "") + ")"
    sets = ["system/particleDict:dx=%.17g" % (1.0 / n), "system/controlDict:endTime=%g" % end,
            "system/controlDict:writeInterval=%g" % end,
            "system/sphSchemes:correction={ type %s; }" % corr,
            "system/sphSchemes:correctedTerms=" + terms,
            "system/sphSchemes:correctedForm=" + (form if corr != "none" else "nonConservative"),
            "system/sphSchemes:shifting={ type %s; }" % shifting,
            "system/sphSchemes:kernel/hOverDx=%g" % hOverDx,
            "constant/physicalProperties:equationOfState/c0=%g" % c0]
    args = [a for s in sets for a in ("-set", s)]
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    subprocess.run([os.path.join(bindir, "generateParticles"), "-case", case] + args, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    t0 = time.time()
    p = subprocess.run([os.path.join(bindir, "wcsphFoam"), "-case", case, "-threads", str(threads)] + args,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    wall = time.time() - t0
    log = p.stdout
    steps = re.findall(r"step (\d+)\s+(\d+) particles", log)
    nsteps = int(steps[-1][0]) if steps else 0
    particleSteps = nsteps * int(steps[-1][1]) if steps else 0
    guard = ""
    if p.returncode != 0:
        g = re.search(r"Stability guard[^:]*: ([a-z -]+)", log)
        guard = g.group(1).strip() if g else "error"
    rows = []
    dat = os.path.join(case, "postProcessing", "taylorGreen", "0", "taylorGreen.dat")
    if os.path.exists(dat):
        rows = [[float(v) for v in l.split()] for l in open(dat) if l.strip() and not l.startswith("#")]
    last = rows[-1] if rows else [0.0] * 7
    out = {"correction": corr, "form": form if corr != "none" else "-", "shifting": shifting,
           "viscosity": viscosity, "n": n,
           "dx": "%.6g" % (1.0 / n), "c0": c0, "hOverDx": hOverDx, "endTime": end, "threads": threads,
           "reached": "%.4f" % last[0], "guard": guard, "L2": "%.5g" % last[1], "energyError": "%.5g" % last[4],
           "maxSpeedError": "%.5g" % (last[5] / last[6] - 1.0 if last[6] > 0 else float("nan")),
           "wallTime": "%.2f" % wall, "steps": nsteps,
           "particleStepsPerSecond": "%.4g" % (particleSteps / wall if wall > 0 else 0)}
    shutil.rmtree(case, ignore_errors=True)
    return out


def report(path):
    rows = list(csv.DictReader(open(path)))
    schemes = {}
    for r in rows:
        if r["guard"] or float(r["reached"]) < float(r["endTime"]) - 1e-9:
            continue
        key = (r["correction"], r["form"], r["shifting"], r.get("viscosity", "plain"), r["c0"], r["hOverDx"])
        schemes.setdefault(key, {})[int(r["n"])] = float(r["L2"])
    print("%-26s %-16s %-10s %-10s %5s %5s  %s" % ("correction", "form", "shifting", "viscosity", "c0", "h/dx",
                                                  "L2 by n; orders"))
    for key, errs in sorted(schemes.items()):
        ns = sorted(errs)
        orders = ["%d->%d: %.2f" % (a, b, math.log(errs[a] / errs[b]) / math.log(b / a))
                  for a, b in zip(ns, ns[1:]) if errs[a] > 0 and errs[b] > 0]
        print("%-26s %-16s %-10s %-10s %5s %5s  %s; %s" % (key + (" ".join("%d:%.3g" % (k, errs[k]) for k in ns),
                                                              ", ".join(orders))))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, nargs="+", default=[25, 50, 100])
    ap.add_argument("--corrections", nargs="+", default=["none", "cspm", "kernelGradientCorrection", "fpm", "kgf"])
    ap.add_argument("--forms", nargs="+", default=["nonConservative", "adjoint", "reverse"])
    ap.add_argument("--shifting", nargs="+", default=["none", "deltaPlus"])
    ap.add_argument("--viscosity", nargs="+", default=["corrected"], choices=["corrected", "plain"])
    ap.add_argument("--c0", type=float, nargs="+", default=[10.0])
    ap.add_argument("--hOverDx", type=float, default=2.0)
    ap.add_argument("--endTime", type=float, default=1.0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--jobs", type=int, default=1, help="runs at once (each on --threads threads)")
    ap.add_argument("--out", default=os.path.join(project, "benchmarks", "taylorGreen.csv"))
    ap.add_argument("--build", default=os.environ.get("SPH_BUILD_DIR", os.path.join(project, "build")))
    ap.add_argument("--report", action="store_true", help="only print the orders of --out")
    a = ap.parse_args()
    if a.report:
        report(a.out)
        return
    bindir = os.path.join(a.build, "bin")
    scratch = tempfile.mkdtemp(prefix="sphTaylorGreen")
    variants = []
    for n in a.n:
        for c0 in a.c0:
            for corr in a.corrections:
                for form in (a.forms if corr != "none" else ["-"]):
                    for sh in a.shifting:
                        for visc in a.viscosity:
                            variants.append((corr, form, sh, visc, n, c0))
    new = not os.path.exists(a.out)
    with open(a.out, "a", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields)
        if new:
            w.writeheader()
        with ThreadPoolExecutor(max_workers=a.jobs) as pool:
            futures = [pool.submit(run, bindir, scratch, c, f, s, v, n, c0, a.hOverDx, a.endTime, a.threads)
                       for c, f, s, v, n, c0 in variants]
            for fut in futures:
                r = fut.result()
                w.writerow(r)
                fh.flush()
                print(" ".join(str(r[k]) for k in fields), flush=True)
    shutil.rmtree(scratch, ignore_errors=True)
    report(a.out)


if __name__ == "__main__":
    sys.exit(main())
